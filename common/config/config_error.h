#pragma once
// One problem found in a configuration: where (file:line:col), which field,
// and why. Everything that loads configuration reports in this form.

#include <string>
#include <vector>

namespace suspension::config {

struct ConfigError {
  std::string file;   // path as given, or "--set" for a command-line override
  int line = 0;       // 1-based; 0 when there is no position (missing file)
  int column = 0;     // 1-based
  std::string field;  // path of the field, e.g. "corner[2].damper_actuator.damping_min_nspm"
  std::string reason;

  // "file:line:col: field: reason"
  std::string to_string() const;
};

using ConfigErrors = std::vector<ConfigError>;

// All errors, one per line.
std::string to_string(const ConfigErrors& errors);

// A loaded configuration, or why it could not be loaded. `value` is only
// meaningful when ok().
template <typename T>
struct Loaded {
  T value;
  ConfigErrors errors;
  bool ok() const { return errors.empty(); }
};

}  // namespace suspension::config
