#include "config/config_error.h"

namespace suspension::config {

std::string ConfigError::to_string() const {
  std::string text = file;
  if (line > 0) {
    text += ':' + std::to_string(line) + ':' + std::to_string(column);
  }
  text += ": ";
  if (!field.empty()) text += field + ": ";
  text += reason;
  return text;
}

std::string to_string(const ConfigErrors& errors) {
  std::string text;
  for (const auto& error : errors) {
    text += error.to_string();
    text += '\n';
  }
  return text;
}

}  // namespace suspension::config
