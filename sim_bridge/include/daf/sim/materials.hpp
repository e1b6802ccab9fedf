#pragma once
// Measured octave-band absorption coefficients of surface materials:
// Resonance Audio's table (what ThreeDWorld used) and Vorlaender's.
#include <stdexcept>
#include <string>
#include <vector>

#include "daf/sim/octave_bands.hpp"

namespace daf::sim {

class AcousticsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Absorption of `name` at 125 Hz .. 8 kHz; throws AcousticsError naming the
// material and listing the known ones.
const BandValues& material_absorption(const std::string& name);
std::vector<std::string> material_names();

// The same absorption in every band (for --absorption A and tests).
BandValues uniform(double alpha);

}  // namespace daf::sim
