// The ECU's own part of a DDS profile: variables and interface names.
#include "dds/profile_text.h"

#include <gtest/gtest.h>

#include <map>
#include <utility>

namespace suspension::dds {
namespace {

ProfileEnvironment fake(std::map<std::string, std::string> variables, std::map<std::string, std::string> interfaces) {
  ProfileEnvironment e;
  e.variable = [variables = std::move(variables)](const std::string& name) -> std::optional<std::string> {
    const auto it = variables.find(name);
    if (it == variables.end()) return std::nullopt;
    return it->second;
  };
  e.interface_address = [interfaces = std::move(interfaces)](const std::string& name) -> std::optional<std::string> {
    const auto it = interfaces.find(name);
    if (it == interfaces.end()) return std::nullopt;
    return it->second;
  };
  return e;
}

TEST(ProfileText, VariablesAndDefaultsAreFilledIn) {
  const auto env = fake({{"SERVER", "10.23.0.1"}, {"EMPTY", ""}}, {});
  const auto out = expand_profile("<a>${SERVER}</a><b>${PORT:-11811}</b><c>${EMPTY:-x}</c>$HOME $ {", "p.xml", env);
  ASSERT_TRUE(out.ok()) << out.error;
  EXPECT_EQ(out.xml, "<a>10.23.0.1</a><b>11811</b><c>x</c>$HOME $ {");
}

TEST(ProfileText, InterfaceVariablesTakeANameOrAnAddress) {
  const auto env =
      fake({{"SUSPENSION_DDS_INTERFACE", "ecu0"}, {"OTHER_INTERFACE", "10.0.0.7"}}, {{"ecu0", "10.23.0.11"}});
  const auto out =
      expand_profile("${SUSPENSION_DDS_INTERFACE} ${OTHER_INTERFACE} ${NOT_INTERFACE_X:-ecu0}", "p.xml", env);
  ASSERT_TRUE(out.ok()) << out.error;
  // Only a *_INTERFACE variable is resolved; a default is a value like any other.
  EXPECT_EQ(out.xml, "10.23.0.11 10.0.0.7 ecu0");
}

TEST(ProfileText, ErrorsNameTheFileLineAndVariable) {
  const auto env = fake({{"SUSPENSION_DDS_INTERFACE", "eth9"}}, {});
  const auto unset = expand_profile("<a/>\n<b>${MISSING}</b>", "deploy/dds/ecus.xml", env);
  EXPECT_FALSE(unset.ok());
  EXPECT_NE(unset.error.find("deploy/dds/ecus.xml"), std::string::npos) << unset.error;
  EXPECT_NE(unset.error.find("line 2"), std::string::npos) << unset.error;
  EXPECT_NE(unset.error.find("${MISSING} is not set"), std::string::npos) << unset.error;
  EXPECT_TRUE(unset.xml.empty());

  const auto no_interface = expand_profile("${SUSPENSION_DDS_INTERFACE}", "f", env);
  EXPECT_NE(no_interface.error.find("SUSPENSION_DDS_INTERFACE='eth9' is neither an IPv4 address nor an interface"),
            std::string::npos)
      << no_interface.error;
  EXPECT_NE(expand_profile("${OPEN", "f", env).error.find("without a closing"), std::string::npos);
  EXPECT_NE(expand_profile("${A B}", "f", env).error.find("not a variable name"), std::string::npos);
}

TEST(ProfileText, TheHostsLoopbackResolves) {
  // The real lookup, on an interface every host (and namespace) has.
  const auto env = ProfileEnvironment::of_this_process();
  EXPECT_EQ(env.interface_address("lo").value_or("none"), "127.0.0.1");
  EXPECT_FALSE(env.interface_address("no-such-interface-0").has_value());
}

TEST(ProfileText, Ipv4AddressesAreRecognised) {
  for (const char* good : {"0.0.0.0", "10.23.0.11", "255.255.255.255", "127.0.0.1"})
    EXPECT_TRUE(is_ipv4_address(good)) << good;
  for (const char* bad :
       {"", "ecu0", "1.2.3", "1.2.3.4.5", "256.1.1.1", "1..2.3", "1.2.3.4.", "1234.1.1.1", "a.b.c.d"}) {
    EXPECT_FALSE(is_ipv4_address(bad)) << bad;
  }
}

}  // namespace
}  // namespace suspension::dds
