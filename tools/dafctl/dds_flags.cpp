#include "dds_flags.hpp"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "daf/runtime/domain_lease.hpp"
#include "daf/runtime/errors.hpp"
#include "daf/runtime/node.hpp"

namespace daf::dafctl {

using config::ConfigError;

std::string DdsFlags::given() const {
  std::string s;
  for (const auto& [flag, value] : {std::pair{"--domain", &domain}, {"--prefix", &prefix}, {"--transport", &transport},
                                    {"--security", &security}})
    if (!value->empty()) s += (s.empty() ? "" : " ") + std::string(flag) + " " + *value;
  return s;
}

void DdsFlags::apply() {
  if (domain == "free") {  // a domain of this process's own, held until it and its children exit
    domain = std::to_string(runtime::lease_free_domain(static_cast<std::size_t>(getpid()) * 2654435761u));
    std::cerr << "dafctl: --domain free: DDS domain " << domain << "\n";
  }
  if (!domain.empty()) {
    std::size_t used = 0;
    int id = -1;
    try {
      id = std::stoi(domain, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != domain.size() || id < 0 || id > runtime::kMaxDomainId)
      throw ConfigError("--domain '" + domain + "' is neither an integer in 0.." + std::to_string(runtime::kMaxDomainId) + " nor 'free'");
  }
  if (!transport.empty() && !runtime::is_transport(transport))
    throw ConfigError("--transport '" + transport + "' is not one of " + runtime::kTransports);
  if (const char c = runtime::bad_prefix_char(prefix))
    throw ConfigError("--prefix '" + prefix + "' holds '" + std::string(1, c) +
                      "': DDS topic names take only letters, digits, '_' and '/'");
  if (!security.empty() && !std::filesystem::is_directory(security))
    throw ConfigError("--security '" + security + "' is not a directory (make one with dafctl security init DIR)");
  if (!domain.empty()) setenv("DAF_DOMAIN_ID", domain.c_str(), 1);
  if (!prefix.empty()) setenv("DAF_TOPIC_PREFIX", prefix.c_str(), 1);
  if (!transport.empty()) setenv("DAF_TRANSPORT", transport.c_str(), 1);
  if (!security.empty()) setenv("DAF_SECURITY_DIR", security.c_str(), 1);
}

void DdsFlags::override_spec(launch::LaunchSpec& spec) const {
  if (!domain.empty()) spec.domain_id = std::stoi(domain);
  if (!prefix.empty()) spec.topic_prefix = prefix;
  if (!transport.empty()) spec.transport = transport;
  if (!security.empty()) spec.security_dir = std::filesystem::absolute(security).lexically_normal().string();
}

DdsFlags& dds_flags() {
  static DdsFlags flags;
  return flags;
}

}  // namespace daf::dafctl
