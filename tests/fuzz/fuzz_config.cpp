// The YAML configuration layer on arbitrary text: a ConfigError naming the
// source, or a Config whose every key can be read back, never a crash.
#include <cstdint>
#include <string>

#include "daf/config/config.hpp"
#include "daf/config/config_error.hpp"

namespace {

void walk(const daf::config::Config& c, int depth) {
  if (depth > 8) return;
  if (c.is_sequence()) {
    for (const auto& e : c.elements()) walk(e, depth + 1);
    return;
  }
  if (!c.is_map()) return;
  for (const auto& k : c.keys()) {
    try {
      (void)c.get_or<std::string>(k, "");
      (void)c.get_or<double>(k, 0.0);
      (void)c.get_or<int>(k, 0);
      (void)c.get_or<bool>(k, false);
    } catch (const daf::config::ConfigError&) {
    }
    walk(c.child(k), depth + 1);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    auto c = daf::config::Config::parse(std::string(reinterpret_cast<const char*>(data), size), "fuzz.yaml");
    walk(c, 0);
    c.set_path("a.b", "1");
  } catch (const daf::config::ConfigError&) {
  }
  return 0;
}
