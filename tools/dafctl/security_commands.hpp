#pragma once
// `dafctl security init DIR`: the files DDS-Security needs (see
// daf/runtime/security.hpp for the layout), made with the openssl command:
// one CA (ECDSA P-256) that signs every identity certificate and the
// governance and permissions documents (S/MIME), and per identity a key,
// a certificate (CN=NAME) and a permissions grant for the domains 0..232.
#include <iosfwd>
#include <string>
#include <vector>

namespace daf::dafctl {

struct SecurityInitOptions {
  std::string dir;
  std::vector<std::string> identities;    // names, as components are named in launch files
  std::vector<std::string> launch_files;  // their component names are identities too
  int days = 3650;                         // validity of certificates and grants
};

// Creates DIR (it must not hold a CA yet); adds identities to an existing
// DIR when its CA is there. Returns 0, or throws a ConfigError.
int security_init(const SecurityInitOptions& options, std::ostream& out);

// The governance document: every domain protected, nothing unauthenticated.
std::string governance_xml();
// The permissions of `identity`: publish and subscribe on every topic of domains 0..232.
std::string permissions_xml(const std::string& identity, const std::string& not_before, const std::string& not_after);


}  // namespace daf::dafctl
