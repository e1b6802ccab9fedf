#pragma once
// DDS-Security for a participant: Fast DDS's built-in PKI-DH authentication,
// Access-Permissions access control and AES-GCM-GMAC encryption, from the
// files `dafctl security init DIR` writes (docs/reliability.md):
//
//   DIR/ca/ca.pem                      the CA (identities and permissions)
//   DIR/governance.p7s                 the domain rules, signed by the CA
//   DIR/identities/NAME/cert.pem       NAME's certificate (CN=NAME), by the CA
//   DIR/identities/NAME/key.pem        its private key
//   DIR/identities/NAME/permissions.p7s  what NAME may do, signed by the CA
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include <string>

namespace daf::runtime {

struct SecurityFiles {
  std::string ca, governance, certificate, private_key, permissions;
};

// The files of `identity` in `dir`; a ConfigError names the first one missing.
SecurityFiles security_files(const std::string& dir, const std::string& identity);

// Adds the security plugin properties of `files` to a participant's QoS.
void enable_security(eprosima::fastdds::dds::DomainParticipantQos& qos, const SecurityFiles& files);

}  // namespace daf::runtime
