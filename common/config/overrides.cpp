#include "config/overrides.h"

#include "config/limits_check.h"

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include <charconv>
#include <optional>

namespace suspension::config {
namespace {

using google::protobuf::FieldDescriptor;
using google::protobuf::Message;

struct Segment {
  std::string name;
  std::optional<std::string> selector;  // text inside [...]
};

std::optional<std::vector<Segment>> split_path(const std::string& path) {
  std::vector<Segment> segments;
  std::size_t start = 0;
  while (start <= path.size()) {
    std::size_t end = path.find('.', start);
    if (end == std::string::npos) end = path.size();
    std::string part = path.substr(start, end - start);
    Segment segment;
    const std::size_t bracket = part.find('[');
    if (bracket != std::string::npos) {
      if (part.back() != ']' || bracket + 2 > part.size() - 1) return std::nullopt;
      segment.selector = part.substr(bracket + 1, part.size() - bracket - 2);
      part.resize(bracket);
    }
    if (part.empty()) return std::nullopt;
    segment.name = part;
    segments.push_back(std::move(segment));
    start = end + 1;
  }
  return segments;
}

std::optional<int> as_index(const std::string& text) {
  int value = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || ptr != text.data() + text.size() || value < 0) return std::nullopt;
  return value;
}

// The element of a repeated message field with `id` equal to `key`.
std::optional<int> find_by_id(const Message& message, const FieldDescriptor* fd, const std::string& key) {
  const auto* reflection = message.GetReflection();
  for (int i = 0; i < reflection->FieldSize(message, fd); ++i) {
    const Message& element = reflection->GetRepeatedMessage(message, fd, i);
    const FieldDescriptor* id = element.GetDescriptor()->FindFieldByName("id");
    if (id != nullptr && id->cpp_type() == FieldDescriptor::CPPTYPE_STRING &&
        element.GetReflection()->GetString(element, id) == key) {
      return i;
    }
  }
  return std::nullopt;
}

// Parses one scalar as text format does, quietly (the caller reports).
bool parse_value(const std::string& value, const FieldDescriptor* fd, Message* message) {
  class Quiet final : public google::protobuf::io::ErrorCollector {
   public:
    void AddError(int, google::protobuf::io::ColumnNumber, const std::string&) override {}
  } quiet;
  google::protobuf::TextFormat::Parser parser;
  parser.RecordErrorsTo(&quiet);
  return parser.ParseFieldValueFromString(value, fd, message);
}

bool apply_one(const std::string& assignment, Message& root, std::set<std::string>& applied, ConfigErrors& errors) {
  auto reject = [&](const std::string& field, const std::string& reason) {
    errors.push_back({"--set", 0, 0, field, reason + " (in '" + assignment + "')"});
    return false;
  };
  const std::size_t equals = assignment.find('=');
  if (equals == std::string::npos || equals == 0) return reject("", "expected path.to.field=value");
  const std::string path = assignment.substr(0, equals);
  std::string value = assignment.substr(equals + 1);
  const auto segments = split_path(path);
  if (!segments) return reject(path, "malformed field path");

  Message* message = &root;
  std::string canonical;
  for (std::size_t s = 0; s < segments->size(); ++s) {
    const Segment& segment = (*segments)[s];
    const bool last = s + 1 == segments->size();
    const FieldDescriptor* fd = message->GetDescriptor()->FindFieldByName(segment.name);
    if (fd == nullptr) {
      return reject(join_path(canonical, segment.name), "no such field in " + message->GetDescriptor()->full_name());
    }
    const auto* reflection = message->GetReflection();
    if (fd->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE) {
      if (last) return reject(join_path(canonical, segment.name), "is a message: set one of its fields");
      if (fd->is_repeated()) {
        if (!segment.selector)
          return reject(join_path(canonical, segment.name), "repeated: select an element with [index] or [id]");
        std::optional<int> index = as_index(*segment.selector);
        if (!index) index = find_by_id(*message, fd, *segment.selector);
        if (!index || *index >= reflection->FieldSize(*message, fd)) {
          return reject(join_path(canonical, segment.name), "no element [" + *segment.selector + "]");
        }
        canonical = join_path(canonical, segment.name, *index);
        message = reflection->MutableRepeatedMessage(message, fd, *index);
      } else {
        if (segment.selector) return reject(join_path(canonical, segment.name), "not a repeated field");
        canonical = join_path(canonical, segment.name);
        message = reflection->MutableMessage(message, fd);
      }
      continue;
    }
    if (!last) return reject(join_path(canonical, segment.name), "is not a message");
    if (fd->is_repeated() || segment.selector) {
      return reject(join_path(canonical, segment.name), "repeated values cannot be overridden; edit the file");
    }
    canonical = join_path(canonical, segment.name);
    if (fd->cpp_type() == FieldDescriptor::CPPTYPE_STRING) {
      if (value.size() >= 2 && (value.front() == '"' || value.front() == '\'') && value.back() == value.front()) {
        value = value.substr(1, value.size() - 2);
      }
      reflection->SetString(message, fd, value);
    } else if (!parse_value(value, fd, message)) {
      return reject(canonical, "cannot read '" + value + "' as " + fd->type_name());
    }
    applied.insert(canonical);
  }
  return true;
}

}  // namespace

bool apply_overrides(const std::vector<std::string>& assignments, Message& message, std::set<std::string>& applied,
                     ConfigErrors& errors) {
  bool ok = true;
  for (const auto& assignment : assignments) ok = apply_one(assignment, message, applied, errors) && ok;
  return ok;
}

}  // namespace suspension::config
