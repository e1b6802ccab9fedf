// The launch-file loader on arbitrary text: a ConfigError naming the file
// and key, or a launch spec, never a crash. Executables are looked up in
// the fuzz build's own directory, where only the fuzz targets live.
#include <cstdint>
#include <string>

#include "daf/config/config_error.hpp"
#include "launch_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto root = daf::config::Config::parse(std::string(reinterpret_cast<const char*>(data), size), "fuzz_launch.yaml");
    (void)daf::launch::parse_launch(root, "/tmp/fuzz_launch.yaml", {"/nonexistent"});
  } catch (const daf::config::ConfigError&) {
  }
  return 0;
}
