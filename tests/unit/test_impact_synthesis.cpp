// Modal impact synthesis against its measured mode tables.
#include <fftw3.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "daf/sim/impact_synthesis.hpp"
#include "daf/sim/materials.hpp"

namespace {

using namespace daf::sim;

std::vector<double> magnitude_spectrum(const std::vector<double>& x, std::size_t nfft) {
  std::vector<double> in(nfft, 0.0);
  std::copy(x.begin(), x.begin() + static_cast<long>(std::min(x.size(), nfft)), in.begin());
  std::vector<fftw_complex> out(nfft / 2 + 1);
  auto plan = fftw_plan_dft_r2c_1d(static_cast<int>(nfft), in.data(), out.data(), FFTW_ESTIMATE);
  fftw_execute(plan);
  fftw_destroy_plan(plan);
  std::vector<double> mag(out.size());
  for (std::size_t i = 0; i < out.size(); ++i) mag[i] = std::hypot(out[i][0], out[i][1]);
  return mag;
}

TEST(ModeTables, NearestBucketAndNamedErrors) {
  const auto t = load_mode_table("metal", 0);  // metal has buckets 1..5
  EXPECT_EQ(t.size_bucket, 1);
  EXPECT_EQ(t.modes.size(), 10u);
  EXPECT_EQ(load_mode_table("wood_soft", 9).size_bucket, 5);
  EXPECT_EQ(available_size_buckets("glass"), (std::vector<int>{2, 3, 4}));
  const auto m2 = load_mode_table("metal", 2);
  EXPECT_NEAR(m2.modes[0].frequency_hz, 2716.2694489708, 1e-9);
  EXPECT_NEAR(m2.modes[0].power_db, 29.6362484528, 1e-9);
  EXPECT_THROW(load_mode_table("unobtainium", 2), AcousticsError);
}

TEST(ImpactSynthesis, SpectralPeaksSitAtTheTableCentreFrequencies) {
  const auto object = load_mode_table("metal", 2), surface = load_mode_table("wood_hard", 2);
  ImpactOptions o;
  o.randomize = false;
  o.mass_kg = 0.1;  // 0.1 ms contact: flat far beyond these modes
  std::mt19937_64 rng(1);
  const auto s = synthesize_impact(object, surface, o, rng);
  const std::size_t nfft = 1 << 18;
  const auto mag = magnitude_spectrum(s.samples, nfft);
  const double hz_per_bin = o.sample_rate / nfft;
  // The five strongest object modes: each has a spectral maximum within 0.5 %.
  auto modes = object.modes;
  std::sort(modes.begin(), modes.end(), [](const Mode& a, const Mode& b) { return a.power_db > b.power_db; });
  for (int i = 0; i < 5; ++i) {
    const double f = modes[i].frequency_hz;
    const auto lo = static_cast<std::size_t>((f * 0.995) / hz_per_bin), hi = static_cast<std::size_t>((f * 1.005) / hz_per_bin);
    const auto peak = std::max_element(mag.begin() + static_cast<long>(lo), mag.begin() + static_cast<long>(hi));
    const double peak_hz = static_cast<double>(peak - mag.begin()) * hz_per_bin;
    // A local maximum (not the slope of a neighbour): higher than 1 % away.
    const auto away = static_cast<std::size_t>(f * 0.01 / hz_per_bin);
    const auto at = static_cast<std::size_t>(peak - mag.begin());
    EXPECT_GT(*peak, mag[at - away]) << f << " Hz";
    EXPECT_GT(*peak, mag[at + away]) << f << " Hz";
    EXPECT_NEAR(peak_hz, f, 2 * hz_per_bin + 1e-3 * f) << "mode " << i;
  }
  double peak = 0;
  for (const double v : s.samples) peak = std::max(peak, std::abs(v));
  EXPECT_DOUBLE_EQ(peak, 1.0);
}

TEST(ImpactSynthesis, DecayFollowsTheTableTimesScaledByResonance) {
  ModeTable one{"test", 0, {{1000.0, 0.0, 0.5}}};
  ModeTable none{"silent", 0, {{30.0, -300.0, 0.001}}};
  ImpactOptions o;
  o.randomize = false;
  o.resonance = 0.4;  // -60 dB at 0.2 s
  std::mt19937_64 rng(1);
  const auto s = synthesize_impact(one, none, o, rng);
  // Envelope ratio between 0.05 s and 0.15 s: -30 dB.
  auto rms = [&](double t) {
    double e = 0;
    const auto a = static_cast<std::size_t>(t * 44100);
    for (std::size_t i = a; i < a + 441; ++i) e += s.samples[i] * s.samples[i];
    return std::sqrt(e / 441);
  };
  EXPECT_NEAR(20 * std::log10(rms(0.15) / rms(0.05)), -30.0, 0.3);
}

TEST(ImpactSynthesis, RandomisedPerImpactAndDeterministicPerSeed) {
  const auto object = load_mode_table("ceramic", 2), surface = load_mode_table("wood_medium", 3);
  ImpactOptions o;
  std::mt19937_64 a(42), b(42), c(43);
  const auto sa = synthesize_impact(object, surface, o, a), sb = synthesize_impact(object, surface, o, b),
             sc = synthesize_impact(object, surface, o, c);
  ASSERT_EQ(sa.samples.size(), sb.samples.size());
  EXPECT_EQ(0, std::memcmp(sa.samples.data(), sb.samples.data(), sa.samples.size() * sizeof(double)));
  EXPECT_NE(sa.modes[0].frequency_hz, sc.modes[0].frequency_hz);
  // Frequencies drawn around the table with a 10 % standard deviation.
  double sum_sq = 0;
  int n = 0;
  for (int seed = 0; seed < 200; ++seed) {
    std::mt19937_64 r(static_cast<std::uint64_t>(seed));
    const auto s = synthesize_impact(object, surface, o, r);
    for (std::size_t i = 0; i < object.modes.size(); ++i) {
      const double rel = s.modes[i].frequency_hz / object.modes[i].frequency_hz - 1;
      sum_sq += rel * rel;
      ++n;
    }
  }
  EXPECT_NEAR(std::sqrt(sum_sq / n), 0.10, 0.01);
}

}  // namespace
