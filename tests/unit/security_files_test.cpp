// The DDS Security files a participant's profile names, checked before
// Fast DDS sees them (common/dds/security_files.h), on key material made
// by tools/pki itself (openssl), then spoiled one way at a time.

#include "dds/security_files.h"

#include <gtest/gtest.h>

#include <unistd.h>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace suspension::dds {
namespace {

namespace fs = std::filesystem;

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << text;
}

class SecurityFiles : public ::testing::Test {
 protected:
  // One vehicle's material for the suite, and a second vehicle's (another CA).
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("security_files_test_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    for (const char* name : {"vehicle", "other"}) {
      const std::string command = std::string(SUSPENSION_SOURCE_DIR) + "/tools/pki --config " + SUSPENSION_SOURCE_DIR +
                                  "/deploy/config/sedan.pb.txt --out " + (root_ / name).string() + " > /dev/null";
      ASSERT_EQ(std::system(command.c_str()), 0) << command;
    }
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }

  // A copy of the vehicle's material to spoil.
  fs::path copy(const std::string& name) {
    fs::path dir = root_ / name;
    fs::remove_all(dir);
    fs::copy(root_ / "vehicle", dir, fs::copy_options::recursive);
    return dir;
  }

  static Properties properties(const fs::path& dir, const std::string& identity) {
    const std::string d = "file://" + dir.string() + "/";
    return {{"dds.sec.auth.plugin", "builtin.PKI-DH"},
            {"dds.sec.auth.builtin.PKI-DH.identity_ca", d + "identity_ca.pem"},
            {"dds.sec.auth.builtin.PKI-DH.identity_certificate", d + identity + "/cert.pem"},
            {"dds.sec.auth.builtin.PKI-DH.private_key", d + identity + "/key.pem"},
            {"dds.sec.access.plugin", "builtin.Access-Permissions"},
            {"dds.sec.access.builtin.Access-Permissions.permissions_ca", d + "permissions_ca.pem"},
            {"dds.sec.access.builtin.Access-Permissions.governance", d + "governance.p7s"},
            {"dds.sec.access.builtin.Access-Permissions.permissions", d + identity + "/permissions.p7s"},
            {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"}};
  }

  static fs::path root_;
};
fs::path SecurityFiles::root_;

TEST_F(SecurityFiles, AnUnsecuredProfileNeedsNothing) {
  EXPECT_FALSE(secured({{"dds.transport.x", "y"}}));
  EXPECT_EQ(check_security_files({}, "corner-FL"), "");
}

TEST_F(SecurityFiles, EveryIdentityToolsPkiMadeHolds) {
  for (const char* who : {"corner-FL", "corner-FR", "corner-RL", "corner-RR", "supervisor", "vehicle", "monitor",
                          "recorder", "other-domain"}) {
    EXPECT_EQ(check_security_files(properties(root_ / "vehicle", who), who), "") << who;
  }
  // Private keys are the owner's alone.
  const auto perms = fs::status(root_ / "vehicle" / "corner-FL" / "key.pem").permissions();
  EXPECT_EQ(perms & (fs::perms::group_all | fs::perms::others_all), fs::perms::none);
  EXPECT_EQ(fs::status(root_ / "vehicle" / "ca" / "identity_ca.key").permissions() & fs::perms::others_all,
            fs::perms::none);
}

TEST_F(SecurityFiles, AnotherServicesIdentityIsRefusedNamingBoth) {
  const std::string why = check_security_files(properties(root_ / "vehicle", "corner-FR"), "corner-FL");
  EXPECT_NE(why.find("corner-FR/cert.pem' is of 'corner-FR', not of 'corner-FL'"), std::string::npos) << why;
}

TEST_F(SecurityFiles, AMissingFileIsNamed) {
  const fs::path dir = copy("missing");
  fs::remove(dir / "corner-FL" / "key.pem");
  const std::string why = check_security_files(properties(dir, "corner-FL"), "corner-FL");
  EXPECT_NE(why.find("the private key '" + (dir / "corner-FL" / "key.pem").string() + "' is missing"),
            std::string::npos)
      << why;
}

TEST_F(SecurityFiles, ARelativeDirectoryIsRefused) {
  auto p = properties(root_ / "vehicle", "corner-FL");
  p[1].second = "file://relative/identity_ca.pem";
  const std::string why = check_security_files(p, "corner-FL");
  EXPECT_NE(why.find("is not a file:///absolute/path"), std::string::npos) << why;
}

TEST_F(SecurityFiles, ACertificateOfAnotherCaIsRefused) {
  const fs::path dir = copy("other_ca");
  fs::copy(root_ / "other" / "corner-FL", dir / "corner-FL",
           fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  const std::string why = check_security_files(properties(dir, "corner-FL"), "corner-FL");
  EXPECT_NE(why.find("does not hold against the identity CA"), std::string::npos) << why;
}

TEST_F(SecurityFiles, AnotherKeyIsRefused) {
  const fs::path dir = copy("other_key");
  fs::copy_file(root_ / "vehicle" / "corner-FR" / "key.pem", dir / "corner-FL" / "key.pem",
                fs::copy_options::overwrite_existing);
  const std::string why = check_security_files(properties(dir, "corner-FL"), "corner-FL");
  EXPECT_NE(why.find("is not the key of"), std::string::npos) << why;
}

TEST_F(SecurityFiles, TamperedPermissionsAreRefused) {
  const fs::path dir = copy("tampered");
  // FL's grant widened to every partition: the signature no longer holds.
  std::string text = read(dir / "corner-FL" / "permissions.p7s");
  const auto at = text.find("<partition>FL</partition>");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 25, "<partition>*</partition> ");
  write(dir / "corner-FL" / "permissions.p7s", text);
  const std::string why = check_security_files(properties(dir, "corner-FL"), "corner-FL");
  EXPECT_NE(why.find("permissions '" + (dir / "corner-FL" / "permissions.p7s").string() +
                     "' is not signed by the permissions CA"),
            std::string::npos)
      << why;
}

TEST_F(SecurityFiles, PermissionsOfAnotherIdentityAreRefused) {
  const fs::path dir = copy("other_grant");
  fs::copy_file(dir / "corner-FR" / "permissions.p7s", dir / "corner-FL" / "permissions.p7s",
                fs::copy_options::overwrite_existing);
  const std::string why = check_security_files(properties(dir, "corner-FL"), "corner-FL");
  EXPECT_NE(why.find("grant 'CN=corner-FR,O=Suspension Vehicle,C=DE', not 'CN=corner-FL"), std::string::npos) << why;
}

TEST_F(SecurityFiles, ExpiredMaterialIsRefused) {
  // tools/pki issues for 3650 days: eleven years on, nothing holds.
  const long long later = static_cast<long long>(std::time(nullptr)) + 11LL * 365 * 24 * 3600;
  const std::string why = check_security_files(properties(root_ / "vehicle", "corner-FL"), "corner-FL", later);
  EXPECT_NE(why.find("certificate has expired"), std::string::npos) << why;
}

}  // namespace
}  // namespace suspension::dds
