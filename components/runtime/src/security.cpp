#include "daf/runtime/security.hpp"

#include <filesystem>

#include "daf/runtime/errors.hpp"

namespace daf::runtime {

namespace fs = std::filesystem;

SecurityFiles security_files(const std::string& dir, const std::string& identity) {
  const fs::path root = fs::absolute(dir);
  const fs::path id = root / "identities" / identity;
  SecurityFiles f{(root / "ca" / "ca.pem").string(), (root / "governance.p7s").string(), (id / "cert.pem").string(),
                  (id / "key.pem").string(), (id / "permissions.p7s").string()};
  for (const auto* file : {&f.ca, &f.governance, &f.certificate, &f.private_key, &f.permissions})
    if (!fs::is_regular_file(*file))
      throw ConfigError("security: " + *file + " is missing (identity '" + identity + "'; create it with dafctl security init " +
                        dir + " --identity " + identity + ")");
  return f;
}

void enable_security(eprosima::fastdds::dds::DomainParticipantQos& qos, const SecurityFiles& f) {
  auto& p = qos.properties().properties();
  const auto set = [&p](const std::string& name, const std::string& value) { p.emplace_back(name, value); };
  set("dds.sec.auth.plugin", "builtin.PKI-DH");
  set("dds.sec.auth.builtin.PKI-DH.identity_ca", "file://" + f.ca);
  set("dds.sec.auth.builtin.PKI-DH.identity_certificate", "file://" + f.certificate);
  set("dds.sec.auth.builtin.PKI-DH.private_key", "file://" + f.private_key);
  set("dds.sec.access.plugin", "builtin.Access-Permissions");
  set("dds.sec.access.builtin.Access-Permissions.permissions_ca", "file://" + f.ca);
  set("dds.sec.access.builtin.Access-Permissions.governance", "file://" + f.governance);
  set("dds.sec.access.builtin.Access-Permissions.permissions", "file://" + f.permissions);
  set("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

}  // namespace daf::runtime
