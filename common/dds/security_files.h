#pragma once
// The DDS Security files a participant's profile names, checked before
// Fast DDS reads them (docs/security.md).
//
// Fast DDS 2.9 refuses a participant whose identity or permissions do not
// hold with "cannot create a participant" and an unspecific log line. A
// service should instead say which file is wrong and why, and refuse to
// start: so every `dds.sec.*` file property is checked here, with OpenSSL
// (the library Fast DDS's plugins use):
//   - each is a `file:///absolute/path` that can be read;
//   - the identity certificate is signed by the identity CA, within its
//     validity, names the identity the program runs as (CN=corner-FL), and
//     the private key is its key;
//   - governance and permissions are S/MIME signed by the permissions CA;
//   - the permissions grant the identity (its subject name) and are
//     within their validity.

#include <string>
#include <utility>
#include <vector>

namespace suspension::dds {

using Properties = std::vector<std::pair<std::string, std::string>>;  // name, value

// True if the properties configure DDS Security (dds.sec.auth.plugin).
bool secured(const Properties& properties);

// Empty if the files hold; else what is wrong, naming the file. `identity`
// is the name the program runs as ("" skips the name check); `now` is the
// time to check validity at (seconds since the epoch; 0: now).
std::string check_security_files(const Properties& properties, const std::string& identity, long long now = 0);

}  // namespace suspension::dds
