#pragma once
// Which Fast DDS XML profile a process uses when none is named.

#include <string>

namespace suspension::dds {

// The default profile file, the first that exists of:
//   $SUSPENSION_DDS_PROFILE, $SUSPENSION_DEPLOY_DIR/dds/local.xml,
//   <install prefix>/share/suspension/dds/local.xml,
//   <source tree>/deploy/dds/local.xml.
// Empty if none does.
std::string default_profile_file();

}  // namespace suspension::dds
