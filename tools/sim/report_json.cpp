#include "sim/report_json.h"

#include "files/regular_file.h"

#include <google/protobuf/util/json_util.h>

#include <cstdio>
#include <fstream>
#include <sstream>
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
  std::string why;
  if (!files::writable_output(path, why)) throw std::runtime_error(why);
  const std::string temporary = path + ".tmp";
  {
    std::ofstream out(temporary, std::ios::trunc);
    if (!(out << json)) throw std::runtime_error("cannot write '" + temporary + "'");
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) throw std::runtime_error("cannot write '" + path + "'");
}

}  // namespace suspension::sim

namespace suspension::sim {

void read_json(const std::string& path, google::protobuf::Message& message) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read '" + path + "'");
  std::stringstream text;
  text << in.rdbuf();
  google::protobuf::util::JsonParseOptions options;
  options.ignore_unknown_fields = true;
  const auto status = google::protobuf::util::JsonStringToMessage(text.str(), &message, options);
  if (!status.ok()) throw std::runtime_error("'" + path + "' is not a report: " + std::string(status.message()));
}

}  // namespace suspension::sim
