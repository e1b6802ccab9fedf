#pragma once
// Datasets of trial sounds: DIR/index.jsonl (one line per instance, with its
// split and metadata) and DIR/audio/NNNNNN.wav. Generated in parallel,
// resumable: an interrupted run keeps every line it wrote, and a rerun makes
// only the instances that are missing.
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "daf/sim/scene.hpp"

namespace daf::sim {

struct DatasetConfig {
  std::vector<std::string> families{"kitchen", "study"};
  bool all_rooms = false;     // rooms: all
  std::size_t count = 8000;
  std::uint64_t seed = 1;
  std::string split;          // "" (mixed 6:1:1 by index) or train | val | test
  std::string sim_config_dir;
  std::string source;         // the YAML file it came from

  // Throws config::ConfigError naming the file and key.
  static DatasetConfig load(const std::string& yaml_file, const std::string& sim_config_dir);
};

// Where instance k comes from: deterministic in (seed, k).
struct DatasetItem {
  std::size_t index = 0;
  std::string split;
  std::string family;
  int room = 0;
  std::uint64_t trial_seed = 0;
};

DatasetItem plan_item(const DatasetConfig& config, const std::vector<RoomFamily>& families, std::size_t index);

struct DatasetProgress {
  std::size_t total = 0, already = 0;
  std::atomic<std::size_t> done{0};
};

// Generates the missing instances with `jobs` threads. `progress` is updated
// as instances finish; `report` (optional) is called about every 200 ms
// from a thread of its own, and once more at the end. Returns the number generated in this run.
std::size_t generate_dataset(const DatasetConfig& config, const std::string& out_dir, int jobs,
                             DatasetProgress& progress, const std::function<void()>& report = {});

}  // namespace daf::sim
