#pragma once
// The octave bands in which the simulator carries absorption and decay:
// 125 Hz to 8 kHz (where the measured tables and the air absorption are given).
#include <array>
#include <vector>

namespace daf::sim {

constexpr int kNumBands = 7;
using BandValues = std::array<double, kNumBands>;
constexpr BandValues kBandCentres = {125, 250, 500, 1000, 2000, 4000, 8000};

// Air absorption, energy attenuation per metre (ISO 9613-1 at about 20 C, 50 % RH).
constexpr BandValues kAirAbsorption = {0.1e-3, 0.3e-3, 0.6e-3, 1.0e-3, 1.9e-3, 5.8e-3, 20.3e-3};

// Index of a band centre in Hz, or -1.
int band_index(double centre_hz);

// Weights of band `band` on the rfft bins of an n-point transform at `fs`:
// cos^2 crossovers half an octave wide around the geometric mid-points of the
// centres, the lowest band reaching down to DC and the highest up to Nyquist.
// The weights of all bands sum to exactly 1 at every frequency, so splitting a
// signal into bands and summing them gives it back.
std::vector<double> band_weights(int band, std::size_t n, double fs);

// band_weights as float, with the range [first, last) of bins where the
// weight is not zero: made once per (band, n, fs) and kept for the process
// (every room impulse response of a length uses the same ones).
struct BandWeights {
  std::vector<float> w;
  std::size_t first = 0, last = 0;
};
const BandWeights& cached_band_weights(int band, std::size_t n, double fs);

}  // namespace daf::sim
