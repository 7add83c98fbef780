#include "sim/report_json.h"

#include "files/regular_file.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/util/json_util.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace suspension::sim {
namespace {

using Json = nlohmann::ordered_json;

bool is_64_bit_integer(const google::protobuf::FieldDescriptor& field) {
  using F = google::protobuf::FieldDescriptor;
  switch (field.type()) {
    case F::TYPE_INT64:
    case F::TYPE_UINT64:
    case F::TYPE_SINT64:
    case F::TYPE_FIXED64:
    case F::TYPE_SFIXED64:
      return true;
    default:
      return false;
  }
}

Json integer_of(const Json& text, const google::protobuf::FieldDescriptor& field) {
  if (!text.is_string()) return text;
  const std::string& digits = text.get_ref<const std::string&>();
  using F = google::protobuf::FieldDescriptor;
  if (field.cpp_type() == F::CPPTYPE_UINT64) return Json(std::stoull(digits));
  return Json(std::stoll(digits));
}

// The proto3 JSON mapping writes 64-bit integers as strings (for readers
// whose numbers are doubles); every reader of these reports (Python, jq,
// nlohmann, protobuf's own parser) takes numbers, and a count of samples
// is a number. Below 2^53 they are exact in a double too.
void integers_as_numbers(Json& json, const google::protobuf::Descriptor& type) {
  for (int i = 0; i < type.field_count(); ++i) {
    const auto& field = *type.field(i);
    const auto it = json.find(field.name());
    if (it == json.end() || field.is_map()) continue;
    if (is_64_bit_integer(field)) {
      if (it->is_array()) {
        for (auto& v : *it) v = integer_of(v, field);
      } else {
        *it = integer_of(*it, field);
      }
    } else if (field.type() == google::protobuf::FieldDescriptor::TYPE_MESSAGE &&
               field.message_type()->file()->package() != "google.protobuf") {
      if (it->is_array()) {
        for (auto& v : *it) integers_as_numbers(v, *field.message_type());
      } else if (it->is_object()) {
        integers_as_numbers(*it, *field.message_type());
      }
    }
  }
}

}  // namespace

std::string to_json(const google::protobuf::Message& message) {
  google::protobuf::util::JsonPrintOptions options;
  options.preserve_proto_field_names = true;
  std::string json;
  const auto status = google::protobuf::util::MessageToJsonString(message, &json, options);
  if (!status.ok()) throw std::runtime_error("cannot print report as JSON: " + status.ToString());
  Json tree = Json::parse(json);
  integers_as_numbers(tree, *message.GetDescriptor());
  return tree.dump(2) + "\n";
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
