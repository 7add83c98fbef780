#pragma once
// A Fast DDS XML profile with the ECU's own part filled in.
//
// Fast DDS 2.9 reads profiles literally, but a deployment over several ECUs
// wants one file for all of them, differing only in what is local: the
// interface DDS uses there. So before the XML reaches Fast DDS,
//   ${NAME}            becomes the environment variable NAME (an error if unset),
//   ${NAME:-default}   becomes NAME, or `default` if NAME is unset or empty;
// and the value of a variable whose name ends in `_INTERFACE` may name a
// network interface (`ecu0`, `eth1`), which becomes that interface's IPv4
// address (the whitelist and locators of Fast DDS 2.9 take addresses only).
// `$` not followed by `{` is left alone.

#include <functional>
#include <optional>
#include <string>
#include <string_view>

namespace suspension::dds {

struct ProfileEnvironment {
  // A variable's value, or nothing if unset.
  std::function<std::optional<std::string>(const std::string& name)> variable;
  // An interface's IPv4 address (dotted), or nothing if there is no such
  // interface or it has no IPv4 address.
  std::function<std::optional<std::string>(const std::string& interface_name)> interface_address;

  // The process's environment and the host's interfaces (getifaddrs).
  static ProfileEnvironment of_this_process();
};

struct ExpandedProfile {
  std::string xml;
  std::string error;  // empty on success; names the file, line and variable
  bool ok() const { return error.empty(); }
};

// `source` names the text in errors (the file's path).
ExpandedProfile expand_profile(std::string_view text, const std::string& source, const ProfileEnvironment& environment);

// True if `text` is a dotted IPv4 address (four numbers 0-255).
bool is_ipv4_address(std::string_view text);

}  // namespace suspension::dds
