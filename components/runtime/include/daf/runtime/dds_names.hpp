#pragma once
// What the DDS layer accepts as a domain id, a transport and a topic name,
// without DDS: the launch-file parser, dafctl's flags and their fuzz target
// check names with it before any participant exists.
#include <string>

namespace daf::runtime {

inline constexpr int kMaxDomainId = 232;  // the RTPS port formula's limit

// The transports there are a participant profile for (daf_<name> in the QoS file).
inline constexpr const char* kTransports = "loopback, udp, lan, lan_udp";
inline bool is_transport(const std::string& name) {
  return name == "loopback" || name == "udp" || name == "lan" || name == "lan_udp";
}

// Whether `transport` carries shared memory (data-sharing is off where it does not).
inline bool has_shared_memory(const std::string& transport) { return transport == "loopback" || transport == "lan"; }

// NodeOptions::frame_bytes: 0 (no data-sharing) or a bound a writer's pool
// of shared slots can afford (64 MiB: a 2048 x 2048 frame with its labels).
inline constexpr long long kMinFrameBytes = 4096;
inline constexpr long long kMaxFrameBytes = 64ll << 20;
// Empty if `bytes` is a valid frame_bytes, else why not.
inline std::string frame_bytes_problem(long long bytes) {
  if (bytes == 0 || (bytes >= kMinFrameBytes && bytes <= kMaxFrameBytes)) return "";
  return std::to_string(bytes) + " is neither 0 (no data-sharing) nor in " + std::to_string(kMinFrameBytes) + ".." +
         std::to_string(kMaxFrameBytes) + " bytes";
}

// Topic prefixes hold what every DDS vendor accepts in a topic name (Cyclone
// is the strictest): letters, digits, '_' and '/'. Returns the first
// character that is not one of those, or '\0' when the prefix is good.
inline char bad_prefix_char(const std::string& prefix) {
  for (const char c : prefix)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '/')) return c;
  return '\0';
}

// The DDS topic a name stands for under `prefix`: a leading '/' makes the
// name absolute (no prefix). The Node and the launch file's graph both
// resolve names with it; the Node refuses an empty name first.
inline std::string resolved_topic(const std::string& name, const std::string& prefix) {
  return !name.empty() && name.front() == '/' ? name.substr(1) : prefix + name;
}

}  // namespace daf::runtime
