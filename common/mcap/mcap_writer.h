#pragma once
// Writes an MCAP file (https://mcap.dev/spec): messages in chunks,
// compressed with zstd, each chunk followed by its message indexes, and at
// the end the summary (schemas, channels, statistics, chunk indexes) with
// its offsets, so that a viewer can seek.
//
// A chunk goes to the file (write(2), no user-space buffer) as soon as it
// is closed: when it holds chunk_bytes, or when the caller flushes. A
// process killed in between loses the open chunk only; what was written
// before reads with any streaming MCAP reader (the summary is missing, the
// chunks are whole).

#include "mcap/mcap_format.h"

#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace suspension::mcap {

enum class Compression { kNone, kZstd };

struct WriterOptions {
  std::string profile{};  // the Header's profile; "" names none of the well-known ones
  std::string library = "suspension";
  Compression compression = Compression::kZstd;
  std::size_t chunk_bytes = 1U << 20;  // records (uncompressed) before a chunk is closed
  int zstd_level = 3;
};

class Writer {
 public:
  // Creates (or truncates) `path` and writes the magic and the header.
  // Throws std::runtime_error naming the file and the reason.
  Writer(std::string path, WriterOptions options = {});
  // Finishes the file if finish() was not called (errors are swallowed
  // there: call finish() to hear of them).
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  // A schema (name, encoding such as "omgidl", the schema text) and a
  // channel on it; ids from 1. Written into the data before the first
  // message that uses them, and again in the summary.
  std::uint16_t add_schema(const std::string& name, const std::string& encoding, const std::string& data);
  std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding,
                            const std::map<std::string, std::string>& metadata = {});

  // One message; times in ns (log: when recorded, publish: when sent).
  void write(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
             std::string_view data);

  // Closes the open chunk (if it holds anything) and writes it out.
  void flush();
  // The last chunk, the end of the data, the summary and the footer. The
  // writer takes nothing after it.
  void finish();

  const std::string& path() const { return path_; }
  std::uint64_t bytes_written() const { return file_offset_; }
  std::uint64_t message_count() const { return message_count_; }
  std::uint64_t chunk_count() const { return chunk_indexes_.size(); }
  bool finished() const { return fd_ < 0; }

 private:
  struct IndexEntry {
    std::uint64_t log_time;
    std::uint64_t offset;  // in the chunk's uncompressed records
  };
  struct ChunkIndex {
    std::uint64_t start_time, end_time, chunk_offset, chunk_length;
    std::map<std::uint16_t, std::uint64_t> message_index_offsets;
    std::uint64_t message_index_length;
    std::uint64_t compressed_size, uncompressed_size;
  };

  void put(const std::string& bytes);  // to the file, counted (and in the data CRC)
  void close_chunk();
  std::string compress(const std::string& records) const;
  void check_open(const char* what) const;

  std::string path_;
  WriterOptions options_;
  int fd_ = -1;
  std::uint64_t file_offset_ = 0;
  std::uint32_t data_crc_ = 0;

  std::vector<std::string> schema_records_;   // content of each Schema record, id - 1
  std::vector<std::string> channel_records_;  // content of each Channel record, id - 1
  std::vector<std::uint16_t> channel_schema_;

  // The open chunk.
  std::string chunk_records_;
  std::map<std::uint16_t, std::vector<IndexEntry>> chunk_index_;
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  bool chunk_has_messages_ = false;

  std::vector<ChunkIndex> chunk_indexes_;
  std::map<std::uint16_t, std::uint64_t> channel_counts_;
  std::uint64_t message_count_ = 0;
  std::uint64_t start_time_ = 0, end_time_ = 0;
};

}  // namespace suspension::mcap
