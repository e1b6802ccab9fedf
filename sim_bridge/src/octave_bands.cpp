#include "daf/sim/octave_bands.hpp"

#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <tuple>

namespace daf::sim {

int band_index(double centre_hz) {
  for (int b = 0; b < kNumBands; ++b)
    if (std::abs(kBandCentres[b] - centre_hz) < 1e-6) return b;
  return -1;
}

std::vector<double> band_weights(int band, std::size_t n, double fs) {
  constexpr double kWidth = 0.5;  // octaves of each crossover
  std::vector<double> w(n / 2 + 1, 0.0);
  const double x_low = std::log2(kBandCentres[band]) - 0.5;   // crossover to the band below
  const double x_high = std::log2(kBandCentres[band]) + 0.5;  // crossover to the band above
  // Weight of "above crossover xc" at x: 0 below the transition, 1 above, cos^2 between.
  auto above = [](double x, double xc) {
    const double t = (x - (xc - kWidth / 2)) / kWidth;
    if (t <= 0) return 0.0;
    if (t >= 1) return 1.0;
    const double s = std::sin(0.5 * M_PI * t);
    return s * s;
  };
  for (std::size_t i = 0; i < w.size(); ++i) {
    const double f = fs * static_cast<double>(i) / static_cast<double>(n);
    const double x = f > 0 ? std::log2(f) : -1e9;
    const double lower = band == 0 ? 1.0 : above(x, x_low);
    const double upper = band == kNumBands - 1 ? 0.0 : above(x, x_high);
    w[i] = lower - upper;
  }
  return w;
}

const BandWeights& cached_band_weights(int band, std::size_t n, double fs) {
  static std::mutex mutex;
  static std::map<std::tuple<int, std::size_t, double>, std::unique_ptr<BandWeights>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  auto& slot = cache[{band, n, fs}];
  if (!slot) {
    slot = std::make_unique<BandWeights>();
    const auto w = band_weights(band, n, fs);
    slot->w.assign(w.begin(), w.end());
    while (slot->first < w.size() && w[slot->first] == 0.0) ++slot->first;
    slot->last = w.size();
    while (slot->last > slot->first && w[slot->last - 1] == 0.0) --slot->last;
  }
  return *slot;
}

}  // namespace daf::sim
