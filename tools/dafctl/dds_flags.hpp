#pragma once
// dafctl's DDS flags (--domain, --prefix, --transport, --security), given
// before or after the subcommand. Precedence, for every process dafctl
// starts or runs in itself: the flag, then (for a launch file's stack) the
// launch file, then the environment (DAF_DOMAIN_ID, DAF_TOPIC_PREFIX,
// DAF_TRANSPORT, DAF_SECURITY_DIR), then the default.
#include <string>

#include "daf/runtime/node.hpp"
#include "launch_file.hpp"

namespace daf::dafctl {

struct DdsFlags {
  std::string domain, prefix, transport, security;  // as typed; empty: not given

  bool any() const { return !domain.empty() || !prefix.empty() || !transport.empty() || !security.empty(); }
  // The flags given, for messages ("--domain 7 --transport udp").
  std::string given() const;
  // Checks every given value (a named ConfigError before anything starts)
  // and exports it to the environment, which components, the launcher's
  // children and NodeOptions::from_environment read.
  // --domain free leases a domain no other process on this host holds
  // (daf/runtime/domain_lease.hpp) and becomes its number.
  void apply();
  // The flags given override a launch file's values.
  void override_spec(launch::LaunchSpec& spec) const;
};

// The flags of this dafctl run (set by main before any command runs).
DdsFlags& dds_flags();
// The Node options of dafctl itself: the environment, once apply() exported the flags to it.
inline runtime::NodeOptions dafctl_node_options() { return runtime::NodeOptions::from_environment("dafctl"); }

}  // namespace daf::dafctl
