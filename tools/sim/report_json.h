#pragma once
// Reports as JSON, with the schema's own snake_case field names. Every field
// that was set is printed (a 0 that was measured appears); a field never set
// is absent (proto2 presence), so "absent" means "not estimated / never".

#include <google/protobuf/message.h>

#include <string>

namespace suspension::sim {

std::string to_json(const google::protobuf::Message& message);
// Writes atomically (temporary file, then rename); throws on failure.
void write_json(const std::string& path, const google::protobuf::Message& message);
// Reads a report written by write_json; throws with the path and the
// parser's reason on failure. Unknown fields are ignored (newer writers).
void read_json(const std::string& path, google::protobuf::Message& message);

}  // namespace suspension::sim
