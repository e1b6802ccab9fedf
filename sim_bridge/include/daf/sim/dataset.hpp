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
#include "daf/sim/shard.hpp"

namespace daf::sim {

struct DatasetConfig {
  std::vector<std::string> families{"kitchen", "study"};
  bool all_rooms = false;     // rooms: all
  std::size_t count = 8000;
  std::uint64_t seed = 1;
  std::string split;          // "" (mixed 6:1:1 by index) or train | val | test
  std::string sim_config_dir;
  std::string source;         // the YAML file it came from
  Shard shard;                // the part of the instances this run makes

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

// Generates the missing instances of the config's shard with `jobs` threads. `progress` is updated
// as instances finish; `report` (optional) is called about every 200 ms
// from a thread of its own, and once more at the end. Returns the number generated in this run.
std::size_t generate_dataset(const DatasetConfig& config, const std::string& out_dir, int jobs,
                             DatasetProgress& progress, const std::function<void()>& report = {});

// Joins the parts of a sharded dataset into OUT: every shard 0..N-1 once,
// made with one config and seed, each complete; OUT gets the index lines
// in index order, the WAV files (hard links where the file system allows)
// and the dataset.json of the unsharded run. Anything wrong (a missing,
// repeated or incomplete part, another config or seed, OUT already a
// dataset) is a config::ConfigError naming it, and nothing is written.
// Returns the number of instances.
std::size_t merge_datasets(const std::vector<std::string>& parts, const std::string& out_dir);

}  // namespace daf::sim
