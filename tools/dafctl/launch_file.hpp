#pragma once
// The launch file: which components `dafctl launch` starts, with what
// configuration, and how it supervises them. Loading validates everything up
// front (names, paths, policies) so a bad file fails before any process starts.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "daf/config/config.hpp"
#include "daf/runtime/dds_names.hpp"

namespace daf::launch {

enum class RestartPolicy { Never, OnFailure };

using KeyValues = std::vector<std::pair<std::string, std::string>>;

struct ComponentSpec {
  std::string name;
  std::string executable;   // resolved absolute path
  std::string config_file;  // absolute, or empty
  std::string host;         // which host runs it (dafctl launch --host); empty: the only host
  KeyValues params;         // flattened dotted keys -> YAML flow text
  KeyValues remap;          // role -> topic
  KeyValues env;            // extra environment
  std::vector<std::string> args;
  // The input and output roles the process has (inputs:, outputs:), checked
  // by the process when it starts; absent: not declared (and not in the graph).
  std::optional<std::vector<std::string>> inputs, outputs;
  RestartPolicy restart = RestartPolicy::Never;
  int max_restarts = 3;
  double backoff_s = 0.5;
  bool required = true;
  bool shutdown_on_exit = false;
};

struct LaunchSpec {
  std::string file;  // as given, for messages
  int domain_id = 0;
  std::string topic_prefix;
  std::string transport = "loopback";  // loopback | udp | lan | lan_udp
  std::string discovery_server;        // "IP:PORT" of a fastdds discovery server; empty: multicast discovery
  std::string security_dir;            // DDS-Security files (dafctl security init); empty: off
  double stop_timeout_s = 5.0;
  std::uint32_t frame_bytes = 0;       // DAF_FRAME_BYTES of every component (runtime::NodeOptions::frame_bytes)
  std::vector<ComponentSpec> components;
};

using runtime::kMaxDomainId;  // daf/runtime/dds_names.hpp

// Loads and validates `file`. Bare executable names are looked up in
// `search_dirs`, then PATH. Throws daf::config::ConfigError naming file and key.
LaunchSpec load_launch_file(const std::string& file, const std::vector<std::string>& search_dirs);
// The same for a parsed file (relative paths are taken from `file`'s directory).
LaunchSpec parse_launch(const config::Config& root, const std::string& file, const std::vector<std::string>& search_dirs);

// Keeps the components of `host` (a distributed launch: each host runs
// dafctl launch FILE --host NAME). Throws a ConfigError naming the hosts
// the file has when none of its components names `host`.
void select_host(LaunchSpec& spec, const std::string& host);

// The directory of the running executable (where dafctl's sibling processes are built).
std::string executable_dir();

// argv of a component: exe --name N [--config F] [--set k=v]... [--remap r=t]... args...
std::vector<std::string> command_line(const ComponentSpec& component);

}  // namespace daf::launch
