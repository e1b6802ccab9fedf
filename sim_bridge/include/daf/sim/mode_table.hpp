#pragma once
// Measured modal-synthesis tables of ThreeDWorld's PyImpact
// (sim_bridge/data/pyimpact_modes, see SOURCE.md there): per material and size
// bucket 0..5, modes with centre frequency cf (Hz), onset power op (dB) and
// decay time rt to -60 dB (s).
#include <string>
#include <vector>

namespace daf::sim {

struct Mode {
  double frequency_hz;
  double power_db;
  double decay_s;
};

struct ModeTable {
  std::string material;
  int size_bucket = 0;  // the bucket actually found (nearest to the one asked)
  std::vector<Mode> modes;
};

// The directory of the shipped tables (DAF_MODE_TABLES overrides).
std::string default_mode_table_dir();

// Table of `material` at the size bucket nearest to `size_bucket` that the
// data has (ties go to the smaller bucket). Throws AcousticsError naming the
// material or the file when nothing can be read.
ModeTable load_mode_table(const std::string& material, int size_bucket, const std::string& dir = default_mode_table_dir());

// The same, read once per process and kept (thread-safe): for hot paths
// such as dataset generation, which would otherwise parse the file per trial.
const ModeTable& cached_mode_table(const std::string& material, int size_bucket);

// Size buckets available for a material, ascending.
std::vector<int> available_size_buckets(const std::string& material, const std::string& dir = default_mode_table_dir());

}  // namespace daf::sim
