#pragma once
// Parsing protobuf text files with positions kept, so that every later check
// can say where in the file a value came from.

#include "config/config_error.h"

#include <google/protobuf/message.h>
#include <google/protobuf/text_format.h>

#include <cstdint>
#include <memory>
#include <string>

namespace suspension::config {

// Where each field of a parsed message stood in its file.
struct SourceMap {
  std::string file;
  std::unique_ptr<google::protobuf::TextFormat::ParseInfoTree> tree =
      std::make_unique<google::protobuf::TextFormat::ParseInfoTree>();
};

// The most a configuration or scenario file may hold: the shipped ones are
// a few kB; the limit only stops a wrong path from being read forever.
inline constexpr std::uintmax_t kMaxTextFileBytes = 4u << 20;

// Reads a whole regular file of at most kMaxTextFileBytes; reports why not
// (missing, not a regular file, too large) for `path` otherwise.
bool read_text_file(const std::string& path, std::string& text, ConfigErrors& errors);

// Parses `path` into `message` (cleared first). Unknown fields, type errors
// and syntax errors are reported with file, line, column and, where it can be
// told, the field. Returns false if anything was reported.
bool parse_text_file(const std::string& path, google::protobuf::Message& message, SourceMap& source,
                     ConfigErrors& errors);

// The same for text held in memory (`name` is used in the messages).
bool parse_text(const std::string& text, const std::string& name, google::protobuf::Message& message, SourceMap& source,
                ConfigErrors& errors);

}  // namespace suspension::config
