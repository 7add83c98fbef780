#pragma once
// Validation of a parsed configuration. The generic part reads the
// (limits) options of the schema (idl/proto/suspension/limits.proto) and
// checks every field that has them; cross-field rules (unique corner ids,
// min < max, ...) use the same Checker so that every error says where.

#include "config/config_error.h"
#include "config/text_proto.h"

#include <google/protobuf/message.h>

#include <set>
#include <string>

namespace suspension::config {

class Checker {
 public:
  // A message at a place in the file.
  struct Node {
    const google::protobuf::Message* message = nullptr;
    const google::protobuf::TextFormat::ParseInfoTree* tree = nullptr;  // null: not in the file
    std::string path;                                                   // "" for the root, "corner[1].damper" below it
    int line = 0;  // where the message itself starts (1-based; 0 unknown)
    int column = 0;
  };

  // `overridden` holds the paths set by --set, reported as such.
  Checker(const SourceMap& source, std::set<std::string> overridden, ConfigErrors& errors)
      : source_(source), overridden_(std::move(overridden)), errors_(errors) {}

  Node root(const google::protobuf::Message& message) const;
  // A sub-message; index for an element of a repeated field, -1 otherwise.
  Node child(const Node& parent, const std::string& field, int index = -1) const;

  // Records an error at `field` of `node` (at the node itself if the field is
  // not in the file).
  void fail(const Node& node, const std::string& field, const std::string& reason, int index = -1);

  // Checks every (limits) option and non-finite value below `node`.
  void check_limits(const Node& node);

  std::size_t error_count() const { return errors_.size(); }

 private:
  ConfigError located(const Node& node, const std::string& field, int index) const;

  const SourceMap& source_;
  std::set<std::string> overridden_;
  ConfigErrors& errors_;
};

// "a.b" + "c" (+ "[i]").
std::string join_path(const std::string& parent, const std::string& field, int index = -1);

}  // namespace suspension::config
