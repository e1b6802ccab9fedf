#pragma once
// Reverberation time measured from an impulse response (ISO 3382): octave-band
// filtering, Schroeder backward integration of h^2 in dB, and a least-squares
// line from -5 dB to -35 dB extrapolated to -60 dB (T30).
#include <vector>

namespace daf::sim {

// Octave band-pass around `centre_hz`: two cascaded RBJ band-pass biquads
// (Q = sqrt(2)), independent of the simulator's own band split.
std::vector<double> octave_filter(const std::vector<double>& h, double fs, double centre_hz);

// Schroeder decay curve in dB (0 dB at t = 0).
std::vector<double> schroeder_decay_db(const std::vector<double>& h);

// T30 in seconds of a (band-filtered) impulse response; NaN when the decay
// does not reach -35 dB.
double t30(const std::vector<double>& band_filtered, double fs);

}  // namespace daf::sim
