#pragma once
// Reads an MCAP file from start to end (https://mcap.dev/spec): schemas,
// channels and messages, in chunks (zstd or uncompressed) or not, checking
// the chunks' CRCs. A file cut short (a recorder killed) is read up to its
// last whole record, and the result says where and why it stopped; a
// file that is not MCAP, or whose records contradict themselves, is
// reported, never thrown.

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <string_view>

namespace suspension::mcap {

struct Schema {
  std::uint16_t id = 0;
  std::string name, encoding, data;
};

struct Channel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;
  std::string topic, message_encoding;
  std::map<std::string, std::string> metadata;
};

struct MessageView {
  const Channel* channel = nullptr;  // never null: a message on an unknown channel stops the read
  std::uint32_t sequence = 0;
  std::uint64_t log_time_ns = 0;
  std::uint64_t publish_time_ns = 0;
  std::string_view data;  // valid during the callback only
};

struct ReadResult {
  bool ok = false;        // read to the footer and the closing magic, nothing wrong
  bool complete = false;  // footer and magic found (the file was finished)
  std::string stopped;    // why the read stopped before the footer ("" when complete)
  std::string profile, library;
  std::map<std::uint16_t, Schema> schemas;
  std::map<std::uint16_t, Channel> channels;
  std::uint64_t messages = 0;
  std::uint64_t chunks = 0;
  std::uint64_t bytes = 0;                // read up to the end of the last whole record
  std::uint64_t statistics_messages = 0;  // the summary's count (complete files)
};

// Every message, in file order; return false from the callback to stop.
ReadResult read_file(const std::string& path, const std::function<bool(const MessageView&)>& on_message);

}  // namespace suspension::mcap
