#include "dds/profile_text.h"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <netinet/in.h>

#include <algorithm>
#include <array>
#include <cstdlib>

namespace suspension::dds {
namespace {

bool ends_with(std::string_view text, std::string_view suffix) {
  return text.size() >= suffix.size() && text.substr(text.size() - suffix.size()) == suffix;
}

bool is_variable_name(std::string_view name) {
  if (name.empty() || (name[0] >= '0' && name[0] <= '9')) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
  });
}

std::optional<std::string> first_ipv4_of(const std::string& interface_name) {
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) return std::nullopt;
  std::optional<std::string> found;
  for (const ifaddrs* a = list; a != nullptr && !found; a = a->ifa_next) {
    if (a->ifa_addr == nullptr || a->ifa_addr->sa_family != AF_INET || interface_name != a->ifa_name) continue;
    std::array<char, INET_ADDRSTRLEN> text{};
    const auto* in = reinterpret_cast<const sockaddr_in*>(a->ifa_addr);
    if (inet_ntop(AF_INET, &in->sin_addr, text.data(), text.size()) != nullptr) found = std::string(text.data());
  }
  freeifaddrs(list);
  return found;
}

}  // namespace

ProfileEnvironment ProfileEnvironment::of_this_process() {
  ProfileEnvironment e;
  e.variable = [](const std::string& name) -> std::optional<std::string> {
    const char* value = std::getenv(name.c_str());
    if (value == nullptr) return std::nullopt;
    return std::string(value);
  };
  e.interface_address = first_ipv4_of;
  return e;
}

bool is_ipv4_address(std::string_view text) {
  int parts = 0;
  std::size_t i = 0;
  while (i <= text.size()) {
    std::size_t j = i;
    int value = 0;
    while (j < text.size() && text[j] >= '0' && text[j] <= '9' && j - i < 3) value = value * 10 + (text[j++] - '0');
    if (j == i || value > 255) return false;
    ++parts;
    if (j == text.size()) return parts == 4;
    if (text[j] != '.' || parts == 4) return false;
    i = j + 1;
  }
  return false;
}

ExpandedProfile expand_profile(std::string_view text, const std::string& source,
                               const ProfileEnvironment& environment) {
  ExpandedProfile out;
  out.xml.reserve(text.size());
  int line = 1;
  auto fail = [&](const std::string& what) {
    out.error = "DDS profile '" + source + "', line " + std::to_string(line) + ": " + what;
    out.xml.clear();
    return out;
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') ++line;
    if (c != '$' || i + 1 >= text.size() || text[i + 1] != '{') {
      out.xml.push_back(c);
      continue;
    }
    const std::size_t close = text.find('}', i + 2);
    const std::size_t newline = text.find('\n', i + 2);
    if (close == std::string_view::npos || (newline != std::string_view::npos && newline < close)) {
      return fail("'${' without a closing '}' on the same line");
    }
    const std::string_view body = text.substr(i + 2, close - i - 2);
    const std::size_t dash = body.find(":-");
    const std::string name(body.substr(0, dash));
    if (!is_variable_name(name)) return fail("'${" + std::string(body) + "}': '" + name + "' is not a variable name");
    std::optional<std::string> value = environment.variable(name);
    if (dash != std::string_view::npos && (!value || value->empty())) value = std::string(body.substr(dash + 2));
    if (!value) return fail("${" + name + "} is not set and has no default (set it, e.g. in /etc/default/suspension)");
    if (ends_with(name, "_INTERFACE") && !is_ipv4_address(*value)) {
      const auto address = environment.interface_address(*value);
      if (!address) {
        return fail(name + "='" + *value + "' is neither an IPv4 address nor an interface with one on this host");
      }
      value = address;
    }
    out.xml += *value;
    i = close;
  }
  return out;
}

}  // namespace suspension::dds
