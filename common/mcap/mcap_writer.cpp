#include "mcap/mcap_writer.h"

#include "mcap/crc32.h"

#include <fcntl.h>
#include <unistd.h>
#include <zstd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <utility>

namespace suspension::mcap {
namespace {

std::string record(Opcode op, const Bytes& content) {
  std::string out;
  append_record(out, op, content.data());
  return out;
}

}  // namespace

Writer::Writer(std::string path, WriterOptions options) : path_(std::move(path)), options_(std::move(options)) {
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error("cannot create '" + path_ + "': " + std::strerror(errno));
  put(std::string(reinterpret_cast<const char*>(kMagic), sizeof kMagic));
  Bytes header;
  header.str(options_.profile);
  header.str(options_.library);
  put(record(Opcode::kHeader, header));
}

Writer::~Writer() {
  if (fd_ < 0) return;
  try {
    finish();
  } catch (...) {  // NOLINT(bugprone-empty-catch): a destructor must not throw; finish() reports
  }
  if (fd_ >= 0) ::close(fd_);
}

void Writer::check_open(const char* what) const {
  if (fd_ < 0) throw std::logic_error(std::string("MCAP writer of '") + path_ + "': " + what + " after finish()");
}

void Writer::put(const std::string& bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error("cannot write '" + path_ + "': " + std::strerror(errno));
    }
    done += static_cast<std::size_t>(n);
  }
  data_crc_ = crc32_update(data_crc_, bytes.data(), bytes.size());
  file_offset_ += bytes.size();
}

std::uint16_t Writer::add_schema(const std::string& name, const std::string& encoding, const std::string& data) {
  check_open("add_schema");
  if (schema_records_.size() >= 0xFFFFU) throw std::length_error("MCAP: more than 65535 schemas");
  const auto id = static_cast<std::uint16_t>(schema_records_.size() + 1);
  Bytes content;
  content.u16(id);
  content.str(name);
  content.str(encoding);
  content.str(data);
  append_record(chunk_records_, Opcode::kSchema, content.data());
  schema_records_.push_back(content.data());
  return id;
}

std::uint16_t Writer::add_channel(std::uint16_t schema_id, const std::string& topic,
                                  const std::string& message_encoding,
                                  const std::map<std::string, std::string>& metadata) {
  check_open("add_channel");
  if (schema_id == 0 || schema_id > schema_records_.size()) {
    throw std::invalid_argument("MCAP channel '" + topic + "': unknown schema " + std::to_string(schema_id));
  }
  if (channel_records_.size() >= 0xFFFFU) throw std::length_error("MCAP: more than 65535 channels");
  // Channel ids from 1 (0 is valid, but reads as "none" to some tools).
  const auto id = static_cast<std::uint16_t>(channel_records_.size() + 1);
  Bytes content;
  content.u16(id);
  content.u16(schema_id);
  content.str(topic);
  content.str(message_encoding);
  content.string_map(metadata);
  append_record(chunk_records_, Opcode::kChannel, content.data());
  channel_records_.push_back(content.data());
  channel_schema_.push_back(schema_id);
  channel_counts_[id] = 0;
  return id;
}

void Writer::write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns,
                   std::uint64_t publish_time_ns, std::string_view data) {
  check_open("write");
  if (channel_id == 0 || channel_id > channel_records_.size()) {
    throw std::invalid_argument("MCAP: message on unknown channel " + std::to_string(channel_id));
  }
  Bytes content;
  content.u16(channel_id);
  content.u32(sequence);
  content.u64(log_time_ns);
  content.u64(publish_time_ns);
  content.raw(data);
  chunk_index_[channel_id].push_back({log_time_ns, chunk_records_.size()});
  append_record(chunk_records_, Opcode::kMessage, content.data());
  if (!chunk_has_messages_) {
    chunk_start_ = chunk_end_ = log_time_ns;
    chunk_has_messages_ = true;
  }
  chunk_start_ = std::min(chunk_start_, log_time_ns);
  chunk_end_ = std::max(chunk_end_, log_time_ns);
  if (message_count_ == 0) start_time_ = end_time_ = log_time_ns;
  start_time_ = std::min(start_time_, log_time_ns);
  end_time_ = std::max(end_time_, log_time_ns);
  ++message_count_;
  ++channel_counts_[channel_id];
  if (chunk_records_.size() >= options_.chunk_bytes) close_chunk();
}

std::string Writer::compress(const std::string& records) const {
  if (options_.compression == Compression::kNone) return records;
  std::string out(ZSTD_compressBound(records.size()), '\0');
  const std::size_t n = ZSTD_compress(out.data(), out.size(), records.data(), records.size(), options_.zstd_level);
  if (ZSTD_isError(n) != 0U) {
    throw std::runtime_error("MCAP '" + path_ + "': zstd: " + ZSTD_getErrorName(n));
  }
  out.resize(n);
  return out;
}

void Writer::close_chunk() {
  if (chunk_records_.empty()) return;
  const std::string packed = compress(chunk_records_);
  Bytes chunk;
  chunk.u64(chunk_has_messages_ ? chunk_start_ : 0);
  chunk.u64(chunk_has_messages_ ? chunk_end_ : 0);
  chunk.u64(chunk_records_.size());
  chunk.u32(crc32_update(0, chunk_records_.data(), chunk_records_.size()));
  chunk.str(options_.compression == Compression::kZstd ? "zstd" : "");
  chunk.u64(packed.size());
  chunk.raw(packed);

  ChunkIndex index{};
  index.start_time = chunk_has_messages_ ? chunk_start_ : 0;
  index.end_time = chunk_has_messages_ ? chunk_end_ : 0;
  index.chunk_offset = file_offset_;
  index.compressed_size = packed.size();
  index.uncompressed_size = chunk_records_.size();
  std::string bytes = record(Opcode::kChunk, chunk);
  index.chunk_length = bytes.size();
  // Message indexes right after the chunk, one per channel in it, in log
  // time order (messages from several readers need not arrive in order).
  std::uint64_t at = file_offset_ + bytes.size();
  const std::uint64_t indexes_start = at;
  for (auto& [channel, entries] : chunk_index_) {
    std::stable_sort(entries.begin(), entries.end(),
                     [](const IndexEntry& a, const IndexEntry& b) { return a.log_time < b.log_time; });
    Bytes content;
    content.u16(channel);
    content.u32(static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& e : entries) {
      content.u64(e.log_time);
      content.u64(e.offset);
    }
    index.message_index_offsets[channel] = at;
    const std::size_t before = bytes.size();
    append_record(bytes, Opcode::kMessageIndex, content.data());
    at += bytes.size() - before;
  }
  index.message_index_length = at - indexes_start;
  put(bytes);
  chunk_indexes_.push_back(std::move(index));
  chunk_records_.clear();
  chunk_index_.clear();
  chunk_has_messages_ = false;
}

void Writer::flush() {
  check_open("flush");
  close_chunk();
}

void Writer::finish() {
  if (fd_ < 0) return;
  close_chunk();
  Bytes data_end;
  data_end.u32(data_crc_);
  put(record(Opcode::kDataEnd, data_end));

  // The summary, grouped by opcode, and where each group starts.
  const std::uint64_t summary_start = file_offset_;
  std::string summary;
  struct Group {
    Opcode op;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  auto group = [&](Opcode op, const std::vector<std::string>& contents) {
    if (contents.empty()) return;
    const std::uint64_t start = summary_start + summary.size();
    for (const auto& c : contents) append_record(summary, op, c);
    groups.push_back({op, start, summary_start + summary.size() - start});
  };
  group(Opcode::kSchema, schema_records_);
  group(Opcode::kChannel, channel_records_);
  Bytes stats;
  stats.u64(message_count_);
  stats.u16(static_cast<std::uint16_t>(schema_records_.size()));
  stats.u32(static_cast<std::uint32_t>(channel_records_.size()));
  stats.u32(0);  // attachments
  stats.u32(0);  // metadata
  stats.u32(static_cast<std::uint32_t>(chunk_indexes_.size()));
  stats.u64(message_count_ > 0 ? start_time_ : 0);
  stats.u64(message_count_ > 0 ? end_time_ : 0);
  Bytes counts;
  for (const auto& [channel, count] : channel_counts_) {
    counts.u16(channel);
    counts.u64(count);
  }
  stats.str(counts.data());
  group(Opcode::kStatistics, {stats.data()});
  std::vector<std::string> chunk_index_records;
  for (const auto& c : chunk_indexes_) {
    Bytes content;
    content.u64(c.start_time);
    content.u64(c.end_time);
    content.u64(c.chunk_offset);
    content.u64(c.chunk_length);
    Bytes offsets;
    for (const auto& [channel, offset] : c.message_index_offsets) {
      offsets.u16(channel);
      offsets.u64(offset);
    }
    content.str(offsets.data());
    content.u64(c.message_index_length);
    content.str(options_.compression == Compression::kZstd ? "zstd" : "");
    content.u64(c.compressed_size);
    content.u64(c.uncompressed_size);
    chunk_index_records.push_back(content.data());
  }
  group(Opcode::kChunkIndex, chunk_index_records);

  const std::uint64_t summary_offset_start = summary_start + summary.size();
  for (const auto& g : groups) {
    Bytes content;
    content.u8(static_cast<std::uint8_t>(g.op));
    content.u64(g.start);
    content.u64(g.length);
    append_record(summary, Opcode::kSummaryOffset, content.data());
  }
  // The footer's CRC covers the summary, the offsets and the footer up to
  // its own crc field.
  Bytes footer_head;
  footer_head.u8(static_cast<std::uint8_t>(Opcode::kFooter));
  footer_head.u64(kFooterContentBytes);
  footer_head.u64(summary_start);
  footer_head.u64(summary_offset_start);
  std::uint32_t crc = crc32_update(0, summary.data(), summary.size());
  crc = crc32_update(crc, footer_head.data().data(), footer_head.size());
  Bytes tail;
  tail.raw(footer_head.data());
  tail.u32(crc);
  tail.raw(kMagic, sizeof kMagic);
  put(summary + tail.data());
  const int fd = fd_;
  fd_ = -1;
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    throw std::runtime_error("cannot finish '" + path_ + "': " + std::strerror(errno));
  }
}

}  // namespace suspension::mcap
