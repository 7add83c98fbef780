#pragma once
// The parts of the MCAP format (https://mcap.dev/spec, major version 0)
// that the writer and the reader share: the magic, the opcodes, and
// little-endian encoding of the field types.

#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <string_view>

namespace suspension::mcap {

inline constexpr unsigned char kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

enum class Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

// Opcode (1 byte) and content length (uint64) before every record.
inline constexpr std::size_t kRecordPrefixBytes = 9;
// A Footer's content: summary_start, summary_offset_start, summary_crc.
inline constexpr std::size_t kFooterContentBytes = 20;

// Appends fields to a byte string, little-endian as the format wants.
class Bytes {
 public:
  void u8(std::uint8_t v) { out_.push_back(static_cast<char>(v)); }
  void u16(std::uint16_t v) { le(v, 2); }
  void u32(std::uint32_t v) { le(v, 4); }
  void u64(std::uint64_t v) { le(v, 8); }
  void raw(const void* data, std::size_t size) { out_.append(static_cast<const char*>(data), size); }
  void raw(std::string_view s) { out_.append(s); }
  // String and "uint32 length-prefixed Bytes".
  void str(std::string_view s) {
    u32(static_cast<std::uint32_t>(s.size()));
    out_.append(s);
  }
  // Map<string, string>: uint32 byte length, then key, value, ...
  void string_map(const std::map<std::string, std::string>& map) {
    Bytes body;
    for (const auto& [k, v] : map) {
      body.str(k);
      body.str(v);
    }
    str(body.out_);
  }
  const std::string& data() const { return out_; }
  std::string& data() { return out_; }
  std::size_t size() const { return out_.size(); }
  void clear() { out_.clear(); }

 private:
  void le(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out_.push_back(static_cast<char>((v >> (8 * i)) & 0xFFU));
  }
  std::string out_;
};

// Appends one record (opcode, length, content) to `out`.
inline void append_record(std::string& out, Opcode op, std::string_view content) {
  Bytes prefix;
  prefix.u8(static_cast<std::uint8_t>(op));
  prefix.u64(content.size());
  out += prefix.data();
  out.append(content);
}

// Reads fields of one record's content; every read checks the bounds and
// a short read leaves ok() false (no exception: the reader says where).
class Fields {
 public:
  Fields(const char* data, std::size_t size) : data_(data), size_(size) {}
  std::uint8_t u8() { return static_cast<std::uint8_t>(le(1)); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(le(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(le(4)); }
  std::uint64_t u64() { return le(8); }
  std::string str() {
    const std::uint32_t n = u32();
    if (!ok_ || n > size_ - at_) {
      ok_ = false;
      return {};
    }
    std::string s(data_ + at_, n);
    at_ += n;
    return s;
  }
  std::map<std::string, std::string> string_map() {
    std::map<std::string, std::string> map;
    const std::uint32_t n = u32();
    if (!ok_ || n > size_ - at_) {
      ok_ = false;
      return map;
    }
    Fields body(data_ + at_, n);
    at_ += n;
    while (body.ok() && body.remaining() > 0) {
      std::string k = body.str();
      std::string v = body.str();
      if (body.ok()) map.emplace(std::move(k), std::move(v));
    }
    if (!body.ok()) ok_ = false;
    return map;
  }
  // The rest of the content, as is (a Message's data).
  std::string_view rest() {
    std::string_view r(data_ + at_, size_ - at_);
    at_ = size_;
    return r;
  }
  std::size_t remaining() const { return size_ - at_; }
  bool ok() const { return ok_; }

 private:
  std::uint64_t le(int n) {
    if (!ok_ || static_cast<std::size_t>(n) > size_ - at_) {
      ok_ = false;
      return 0;
    }
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(static_cast<unsigned char>(data_[at_ + i])) << (8 * i);
    at_ += static_cast<std::size_t>(n);
    return v;
  }
  const char* data_;
  std::size_t size_;
  std::size_t at_ = 0;
  bool ok_ = true;
};

}  // namespace suspension::mcap
