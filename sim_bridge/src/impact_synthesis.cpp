#include "daf/sim/impact_synthesis.hpp"

#include <algorithm>
#include <cmath>

namespace daf::sim {
namespace {

std::vector<Mode> draw(const ModeTable& table, bool randomize, std::mt19937_64& rng) {
  std::vector<Mode> out;
  std::normal_distribution<double> unit(0.0, 1.0);
  for (const auto& m : table.modes) {
    Mode d = m;
    d.decay_s = std::max(m.decay_s, 0.001);  // three tables hold a negative rt: clamp, as PyImpact does
    if (randomize) {
      d.frequency_hz = std::max(20.0, m.frequency_hz + unit(rng) * m.frequency_hz / 10);
      d.power_db = m.power_db + unit(rng) * 10;
      d.decay_s = std::max(0.001, d.decay_s + unit(rng) * d.decay_s / 10);
    }
    out.push_back(d);
  }
  return out;
}

}  // namespace

ImpactSound synthesize_impact(const ModeTable& object, const ModeTable& surface, const ImpactOptions& o,
                              std::mt19937_64& rng) {
  ImpactSound s;
  s.modes = draw(object, o.randomize, rng);
  const auto floor_modes = draw(surface, o.randomize, rng);
  s.modes.insert(s.modes.end(), floor_modes.begin(), floor_modes.end());
  const double nyquist = o.sample_rate / 2;
  double longest = 0;
  for (const auto& m : s.modes) longest = std::max(longest, m.decay_s * o.resonance);
  const auto n = static_cast<std::size_t>(std::ceil(std::min(longest, o.max_seconds) * o.sample_rate)) + 1;
  std::vector<double> modal(n, 0.0);
  for (const auto& m : s.modes) {
    if (m.frequency_hz >= nyquist) continue;  // above what the sample rate carries
    const double amp = std::pow(10.0, m.power_db / 20), w = 2 * M_PI * m.frequency_hz / o.sample_rate;
    const double decay = -60.0 / (m.decay_s * o.resonance) / 20 * std::log(10.0) / o.sample_rate;  // ln-amplitude per sample
    // amp e^(decay n) cos(w n) as the real part of a phasor turned by
    // e^(decay + i w) each sample: one complex product instead of cos and exp.
    const double step_re = std::exp(decay) * std::cos(w), step_im = std::exp(decay) * std::sin(w);
    double re = amp, im = 0;
    const double floor_level = amp * 1e-5;  // -100 dB: the rest adds nothing audible
    for (std::size_t i = 0; i < n; ++i) {
      modal[i] += re;
      const double next_re = re * step_re - im * step_im;
      im = re * step_im + im * step_re;
      re = next_re;
      if ((i & 1023) == 0 && std::abs(re) + std::abs(im) < floor_level) break;
    }
  }
  // Contact force: a half sine of min(1 ms per kg, 2 ms).
  const double contact_s = std::min(0.001 * o.mass_kg, 0.002);
  const auto k = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(contact_s * o.sample_rate)));
  std::vector<double> force(k);
  for (std::size_t i = 0; i < k; ++i) force[i] = std::sin(M_PI * (static_cast<double>(i) + 0.5) / static_cast<double>(k));
  s.samples.assign(n + k - 1, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    if (modal[i] != 0.0)
      for (std::size_t j = 0; j < k; ++j) s.samples[i + j] += modal[i] * force[j];
  double peak = 0;
  for (const double v : s.samples) peak = std::max(peak, std::abs(v));
  if (peak > 0)
    for (auto& v : s.samples) v /= peak;
  return s;
}

}  // namespace daf::sim
