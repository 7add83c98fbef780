#include "mcap/mcap_reader.h"

#include "mcap/crc32.h"
#include "mcap/mcap_format.h"

#include <zstd.h>

#include <cstring>
#include <fstream>
#include <string>

namespace suspension::mcap {
namespace {

// A record's content is held in memory: refuse lengths no recording of
// ours reaches (a corrupt length must not allocate the machine away).
constexpr std::uint64_t kMaxRecordBytes = std::uint64_t{1} << 31;

class Scan {
 public:
  Scan(ReadResult& result, const std::function<bool(const MessageView&)>& on_message)
      : r_(result), on_message_(on_message) {}

  // One record; false: stop (r_.stopped says why, or the caller stopped).
  bool record(std::uint8_t op, const std::string& content, bool in_chunk) {
    Fields f(content.data(), content.size());
    switch (static_cast<Opcode>(op)) {
      case Opcode::kHeader:
        r_.profile = f.str();
        r_.library = f.str();
        return check(f, "header");
      case Opcode::kSchema: {
        Schema s;
        s.id = f.u16();
        s.name = f.str();
        s.encoding = f.str();
        s.data = f.str();
        if (!check(f, "schema")) return false;
        if (!data_ended_) r_.schemas[s.id] = std::move(s);
        return true;
      }
      case Opcode::kChannel: {
        Channel c;
        c.id = f.u16();
        c.schema_id = f.u16();
        c.topic = f.str();
        c.message_encoding = f.str();
        c.metadata = f.string_map();
        if (!check(f, "channel")) return false;
        if (c.schema_id != 0 && r_.schemas.count(c.schema_id) == 0 && !data_ended_) {
          return stop("channel '" + c.topic + "' names schema " + std::to_string(c.schema_id) +
                      " before it is defined");
        }
        if (!data_ended_) r_.channels[c.id] = std::move(c);
        return true;
      }
      case Opcode::kMessage: {
        MessageView m;
        const std::uint16_t channel = f.u16();
        m.sequence = f.u32();
        m.log_time_ns = f.u64();
        m.publish_time_ns = f.u64();
        if (!check(f, "message")) return false;
        m.data = f.rest();
        const auto it = r_.channels.find(channel);
        if (it == r_.channels.end())
          return stop("message on channel " + std::to_string(channel) + " before its channel");
        m.channel = &it->second;
        ++r_.messages;
        if (!on_message_(m)) {
          r_.stopped = "stopped by the caller";
          return false;
        }
        return true;
      }
      case Opcode::kChunk:
        if (in_chunk) return stop("a chunk inside a chunk");
        return chunk(f);
      case Opcode::kDataEnd:
        data_ended_ = true;
        return true;
      case Opcode::kStatistics:
        r_.statistics_messages = f.u64();
        return check(f, "statistics");
      default:  // indexes, summary offsets, attachments, metadata: not needed here
        return true;
    }
  }

  bool data_ended() const { return data_ended_; }
  bool stop(const std::string& why) {
    r_.stopped = why;
    return false;
  }

 private:
  bool check(const Fields& f, const char* what) {
    if (f.ok()) return true;
    return stop(std::string(what) + " record shorter than its fields");
  }

  bool chunk(Fields& f) {
    f.u64();  // message start and end times
    f.u64();
    const std::uint64_t uncompressed_size = f.u64();
    const std::uint32_t crc = f.u32();
    const std::string compression = f.str();
    const std::uint64_t packed_size = f.u64();
    if (!check(f, "chunk")) return false;
    if (packed_size != f.remaining()) return stop("chunk records length does not match the record");
    if (uncompressed_size > kMaxRecordBytes) return stop("chunk of " + std::to_string(uncompressed_size) + " bytes");
    const std::string_view packed = f.rest();
    std::string records;
    if (compression.empty()) {
      records.assign(packed);
    } else if (compression == "zstd") {
      records.resize(uncompressed_size);
      const std::size_t n = ZSTD_decompress(records.data(), records.size(), packed.data(), packed.size());
      if (ZSTD_isError(n) != 0U) return stop(std::string("chunk: zstd: ") + ZSTD_getErrorName(n));
      if (n != uncompressed_size) return stop("chunk decompressed to a size other than its uncompressed_size");
    } else {
      return stop("chunk compressed with '" + compression + "' (this reader knows zstd and none)");
    }
    if (crc != 0 && crc32_update(0, records.data(), records.size()) != crc) return stop("chunk CRC mismatch");
    ++r_.chunks;
    std::size_t at = 0;
    while (at < records.size()) {
      if (records.size() - at < kRecordPrefixBytes) return stop("record cut short inside a chunk");
      Fields prefix(records.data() + at, kRecordPrefixBytes);
      const std::uint8_t op = prefix.u8();
      const std::uint64_t length = prefix.u64();
      at += kRecordPrefixBytes;
      if (length > records.size() - at) return stop("record longer than its chunk");
      const std::string content(records.data() + at, length);
      at += length;
      if (!record(op, content, true)) return false;
    }
    return true;
  }

  ReadResult& r_;
  const std::function<bool(const MessageView&)>& on_message_;
  bool data_ended_ = false;
};

}  // namespace

ReadResult read_file(const std::string& path, const std::function<bool(const MessageView&)>& on_message) {
  ReadResult r;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    r.stopped = "cannot open '" + path + "': " + std::strerror(errno);
    return r;
  }
  char magic[sizeof kMagic];
  if (!in.read(magic, sizeof magic) || std::memcmp(magic, kMagic, sizeof kMagic) != 0) {
    r.stopped = "'" + path + "' does not start with the MCAP magic";
    return r;
  }
  r.bytes = sizeof kMagic;
  Scan scan(r, on_message);
  std::string content;
  bool first = true;
  while (true) {
    char prefix_bytes[kRecordPrefixBytes];
    in.read(prefix_bytes, sizeof prefix_bytes);
    if (in.gcount() == 0) {
      r.stopped = "ends after " + std::to_string(r.bytes) + " bytes without a footer (not finished)";
      return r;
    }
    if (in.gcount() != static_cast<std::streamsize>(sizeof prefix_bytes)) {
      r.stopped = "cut short at byte " + std::to_string(r.bytes) + " (inside a record header)";
      return r;
    }
    Fields prefix(prefix_bytes, sizeof prefix_bytes);
    const std::uint8_t op = prefix.u8();
    const std::uint64_t length = prefix.u64();
    if (first && op != static_cast<std::uint8_t>(Opcode::kHeader)) {
      r.stopped = "the first record is not a header";
      return r;
    }
    first = false;
    if (length > kMaxRecordBytes) {
      r.stopped = "record of " + std::to_string(length) + " bytes at byte " + std::to_string(r.bytes);
      return r;
    }
    content.resize(length);
    in.read(content.data(), static_cast<std::streamsize>(length));
    if (in.gcount() != static_cast<std::streamsize>(length)) {
      r.stopped =
          "cut short at byte " + std::to_string(r.bytes) + " (inside a record of " + std::to_string(length) + " bytes)";
      return r;
    }
    r.bytes += kRecordPrefixBytes + length;
    if (op == static_cast<std::uint8_t>(Opcode::kFooter)) {
      char tail[sizeof kMagic];
      if (!in.read(tail, sizeof tail) || std::memcmp(tail, kMagic, sizeof kMagic) != 0) {
        r.stopped = "no closing magic after the footer";
        return r;
      }
      r.bytes += sizeof kMagic;
      r.complete = true;
      r.ok = scan.data_ended();
      if (!r.ok) r.stopped = "footer without the end of the data";
      return r;
    }
    if (!scan.record(op, content, false)) return r;
  }
}

}  // namespace suspension::mcap
