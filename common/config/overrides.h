#pragma once
// Command-line overrides of configuration fields: `--set path.to.field=value`.
// A path walks sub-messages by field name; an element of a repeated field is
// chosen by index (`corner[0]`) or by its `id` (`corner[FL]`). The value is
// written as in a text file (numbers, true/false, enum names; strings with
// or without quotes). The result is validated like the file itself.

#include "config/config_error.h"

#include <google/protobuf/message.h>

#include <set>
#include <string>
#include <vector>

namespace suspension::config {

// Applies each "path=value" in order. `applied` receives the canonical path
// of each field set ("corner[0].x_m"), so later checks can say an error came
// from --set. Returns false if any override was rejected.
bool apply_overrides(const std::vector<std::string>& assignments, google::protobuf::Message& message,
                     std::set<std::string>& applied, ConfigErrors& errors);

}  // namespace suspension::config
