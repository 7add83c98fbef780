#include "config/text_proto.h"

#include "files/regular_file.h"

#include <google/protobuf/io/tokenizer.h>

#include <cctype>
#include <fstream>
#include <sstream>
#include <vector>

namespace suspension::config {
namespace {

// The identifier before the ':' that precedes `column` on `line_text`: the
// protobuf parser names the field for unknown fields but not for a value of
// the wrong type, and an error should always name its field.
std::string field_before(const std::string& line_text, int column) {
  if (line_text.empty()) return {};
  auto pos = static_cast<std::size_t>(std::max(0, std::min<int>(column, static_cast<int>(line_text.size()) - 1)));
  const std::size_t colon = line_text.rfind(':', pos);
  if (colon == std::string::npos) return {};
  std::size_t end = colon;
  while (end > 0 && std::isspace(static_cast<unsigned char>(line_text[end - 1])) != 0) --end;
  std::size_t begin = end;
  while (begin > 0 &&
         (std::isalnum(static_cast<unsigned char>(line_text[begin - 1])) != 0 || line_text[begin - 1] == '_')) {
    --begin;
  }
  return line_text.substr(begin, end - begin);
}

class Collector final : public google::protobuf::io::ErrorCollector {
 public:
  Collector(const std::string& name, const std::string& text, ConfigErrors& errors) : name_(name), errors_(errors) {
    std::istringstream stream(text);
    for (std::string line; std::getline(stream, line);) lines_.push_back(line);
  }

  void AddError(int line, google::protobuf::io::ColumnNumber column, const std::string& message) override {
    add(line, column, message);
  }
  void AddWarning(int line, google::protobuf::io::ColumnNumber column, const std::string& message) override {
    add(line, column, "warning treated as error: " + message);
  }

 private:
  void add(int line, int column, const std::string& message) {
    ConfigError error;
    error.file = name_;
    error.line = line + 1;
    error.column = column + 1;
    if (line >= 0 && static_cast<std::size_t>(line) < lines_.size()) {
      error.field = field_before(lines_[static_cast<std::size_t>(line)], column);
    }
    error.reason = message;
    errors_.push_back(std::move(error));
  }

  const std::string& name_;
  ConfigErrors& errors_;
  std::vector<std::string> lines_;
};

}  // namespace

bool parse_text(const std::string& text, const std::string& name, google::protobuf::Message& message, SourceMap& source,
                ConfigErrors& errors) {
  const std::size_t before = errors.size();
  message.Clear();
  source.file = name;
  source.tree = std::make_unique<google::protobuf::TextFormat::ParseInfoTree>();
  Collector collector(name, text, errors);
  google::protobuf::TextFormat::Parser parser;
  parser.RecordErrorsTo(&collector);
  parser.WriteLocationsTo(source.tree.get());
  parser.AllowUnknownField(false);
  parser.AllowUnknownExtension(false);
  parser.AllowPartialMessage(true);  // required fields are checked by limits_check
  if (!parser.ParseFromString(text, &message) && errors.size() == before) {
    errors.push_back({name, 0, 0, "", "not a valid " + message.GetTypeName() + " text file"});
  }
  return errors.size() == before;
}

bool read_text_file(const std::string& path, std::string& text, ConfigErrors& errors) {
  // Only a regular file, and a bounded one: /dev/zero or a FIFO would be
  // read until killed (issue 22), a directory "opens" and reads nothing.
  std::string why;
  bool missing = false;
  if (!files::readable_input(path, kMaxTextFileBytes, why, &missing)) {
    errors.push_back({path, 0, 0, "", missing ? "cannot open file" : why});
    return false;
  }
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    errors.push_back({path, 0, 0, "", "cannot open file"});
    return false;
  }
  std::ostringstream stream;
  stream << file.rdbuf();
  text = stream.str();
  return true;
}

bool parse_text_file(const std::string& path, google::protobuf::Message& message, SourceMap& source,
                     ConfigErrors& errors) {
  std::string text;
  if (!read_text_file(path, text, errors)) return false;
  return parse_text(text, path, message, source, errors);
}

}  // namespace suspension::config
