#include "dds/profile.h"

#include <cstdlib>
#include <filesystem>

namespace suspension::dds {

std::string default_profile_file() {
  std::error_code ec;
  auto exists = [&ec](const std::filesystem::path& p) { return std::filesystem::is_regular_file(p, ec); };
  if (const char* explicit_file = std::getenv("SUSPENSION_DDS_PROFILE");
      explicit_file != nullptr && *explicit_file != '\0') {
    return explicit_file;
  }
  if (const char* deploy = std::getenv("SUSPENSION_DEPLOY_DIR"); deploy != nullptr && *deploy != '\0') {
    const auto candidate = std::filesystem::path(deploy) / "dds" / "local.xml";
    if (exists(candidate)) return candidate.string();
  }
  for (const char* dir : {SUSPENSION_INSTALL_DEPLOY_DIR, SUSPENSION_SOURCE_DEPLOY_DIR}) {
    const auto candidate = std::filesystem::path(dir) / "dds" / "local.xml";
    if (exists(candidate)) return candidate.string();
  }
  return {};
}

}  // namespace suspension::dds
