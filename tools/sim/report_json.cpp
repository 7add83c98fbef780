#include "sim/report_json.h"

#include <google/protobuf/util/json_util.h>

#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace suspension::sim {

std::string to_json(const google::protobuf::Message& message) {
  google::protobuf::util::JsonPrintOptions options;
  options.add_whitespace = true;
  options.preserve_proto_field_names = true;
  std::string json;
  const auto status = google::protobuf::util::MessageToJsonString(message, &json, options);
  if (!status.ok()) throw std::runtime_error("cannot print report as JSON: " + status.ToString());
  return json;
}

void write_json(const std::string& path, const google::protobuf::Message& message) {
  const std::string json = to_json(message);
  const std::string temporary = path + ".tmp";
  {
    std::ofstream out(temporary, std::ios::trunc);
    if (!(out << json)) throw std::runtime_error("cannot write '" + temporary + "'");
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) throw std::runtime_error("cannot write '" + path + "'");
}

}  // namespace suspension::sim
