#pragma once
// The one sequence every configuration file goes through: parse with
// positions, apply --set overrides, check the schema's (limits), then the
// file type's own cross-field rules.

#include "config/config_error.h"
#include "config/limits_check.h"
#include "config/overrides.h"
#include "config/text_proto.h"

#include <set>
#include <string>
#include <vector>

namespace suspension::config {

// rules(Checker&, const Checker::Node& root, Message&) adds the file type's
// own checks (and may normalise values, such as resolving paths).
template <typename Message, typename Rules>
Loaded<Message> parse_checked(const std::string& text, const std::string& name,
                              const std::vector<std::string>& overrides, Rules&& rules) {
  Loaded<Message> result;
  SourceMap source;
  if (!parse_text(text, name, result.value, source, result.errors)) return result;
  std::set<std::string> overridden;
  if (!apply_overrides(overrides, result.value, overridden, result.errors)) return result;
  Checker checker(source, overridden, result.errors);
  const auto root = checker.root(result.value);
  checker.check_limits(root);
  rules(checker, root, result.value);
  return result;
}

}  // namespace suspension::config
