#pragma once
// Modal synthesis of one impact, as ThreeDWorld's PyImpact does it: the
// object's modes and the struck surface's modes, each mode
//   10^(p/20) cos(2 pi f t) 10^(-(60 t / (rt * resonance)) / 20),
// drawn per impact around the table (f ~ N(cf, cf/10) >= 20 Hz,
// p ~ N(op, 10 dB), rt ~ N(rt, rt/10) >= 1 ms), summed and convolved with a
// half-sine contact force of min(0.001 * mass, 2 ms) seconds.
#include <random>
#include <vector>

#include "daf/sim/mode_table.hpp"

namespace daf::sim {

struct ImpactOptions {
  double sample_rate = 44100;
  double mass_kg = 0.2;
  double resonance = 0.45;  // decay-time scale of the object (objects.csv: 0.15 .. 0.65)
  bool randomize = true;    // false: modes exactly as in the tables (for tests)
  double max_seconds = 2.0;
};

struct ImpactSound {
  std::vector<double> samples;   // peak-normalised to 1
  std::vector<Mode> modes;       // the modes as drawn for this impact (object, then surface)
};

ImpactSound synthesize_impact(const ModeTable& object, const ModeTable& surface, const ImpactOptions& options,
                              std::mt19937_64& rng);

}  // namespace daf::sim
