// The lane transform (components/audio/src/lane_fft.hpp) against the DFT's
// definition summed in long double: every bin of every lane, for every size
// the features use and more; and each lane independent of the others.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <random>
#include <vector>

#include "lane_fft.hpp"

namespace {

// Four lanes: this file is compiled for any x86-64 (whose registers hold
// two), so GCC splits each vector in two; the arithmetic is the same.
constexpr std::size_t kLanes = 4;
using Vec = daf::audio::lanes::Lanes<kLanes>::Vec;
using daf::audio::lanes::RealFftPlan;
using VecArray = daf::audio::lanes::VecArray<kLanes>;

// signal[l][s]: lane l's samples; returns spectrum[l][k], k = 0 .. n/2.
std::vector<std::vector<std::complex<double>>> lane_spectra(const RealFftPlan& plan, const std::vector<std::vector<double>>& signal) {
  VecArray re(plan.m), im(plan.m);
  std::vector<std::vector<std::complex<double>>> out(kLanes, std::vector<std::complex<double>>(plan.m + 1));
  daf::audio::lanes::real_fft(
      plan, re.data(), im.data(),
      [&](std::size_t s) {
        Vec v;
        for (std::size_t l = 0; l < kLanes; ++l) v[l] = signal[l][s];
        return v;
      },
      [&](std::size_t k, Vec r, Vec i) {
        for (std::size_t l = 0; l < kLanes; ++l) out[l][k] = {r[l], i[l]};
      });
  return out;
}

std::vector<std::vector<double>> random_lanes(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  std::vector<std::vector<double>> x(kLanes, std::vector<double>(n));
  for (auto& lane : x)
    for (double& v : lane) v = normal(rng);
  return x;
}

TEST(LaneFft, EveryBinOfEveryLaneIsTheDftsDefinition) {
  for (std::size_t n = 8; n <= 1024; n *= 2) {
    const RealFftPlan plan(n);
    const auto x = random_lanes(n, static_cast<unsigned>(n));
    const auto ours = lane_spectra(plan, x);
    for (std::size_t l = 0; l < kLanes; ++l) {
      long double energy = 0;
      for (const double v : x[l]) energy += static_cast<long double>(v) * v;
      double worst = 0;
      for (std::size_t k = 0; k <= n / 2; ++k) {
        std::complex<long double> sum = 0;
        for (std::size_t s = 0; s < n; ++s) {
          const long double angle = -2 * static_cast<long double>(M_PI) * static_cast<long double>(k * s % n) / static_cast<long double>(n);
          sum += static_cast<long double>(x[l][s]) * std::complex<long double>(std::cos(angle), std::sin(angle));
        }
        worst = std::max(worst, static_cast<double>(std::abs(std::complex<long double>(ours[l][k].real(), ours[l][k].imag()) - sum)));
      }
      // A radix-2 transform's error grows as log2(n) ulps of the signal's norm.
      EXPECT_LE(worst, 1e-15 * std::log2(static_cast<double>(n)) * 4 * std::sqrt(static_cast<double>(energy))) << "n " << n << " lane " << l;
    }
  }
}

TEST(LaneFft, AnImpulseAndACosineGiveTheirHandComputedSpectra) {
  const std::size_t n = 16;
  const RealFftPlan plan(n);
  std::vector<std::vector<double>> x(kLanes, std::vector<double>(n, 0.0));
  x[0][0] = 1;  // an impulse: every bin 1
  for (std::size_t s = 0; s < n; ++s) x[1][s] = std::cos(2 * M_PI * 3 * static_cast<double>(s) / n);  // bin 3: n / 2
  const auto y = lane_spectra(plan, x);
  for (std::size_t k = 0; k <= n / 2; ++k) {
    EXPECT_NEAR(y[0][k].real(), 1.0, 1e-15);
    EXPECT_NEAR(y[0][k].imag(), 0.0, 1e-15);
    EXPECT_NEAR(std::abs(y[1][k]), k == 3 ? 8.0 : 0.0, 1e-14) << k;
    EXPECT_EQ(y[2][k], std::complex<double>(0, 0));  // zeros in, zeros out
  }
}

TEST(LaneFft, ALanesResultDoesNotDependOnTheOtherLanes) {
  const RealFftPlan plan(512);
  auto x = random_lanes(512, 3);
  const auto together = lane_spectra(plan, x);
  for (std::size_t l = 1; l < kLanes; ++l) std::fill(x[l].begin(), x[l].end(), 0.0);
  const auto alone = lane_spectra(plan, x);
  for (std::size_t k = 0; k <= 256; ++k) EXPECT_EQ(together[0][k], alone[0][k]) << k;  // the same bits
}

TEST(LaneFft, ASizeThatIsNotAPowerOfTwoIsNamed) {
  EXPECT_THROW(RealFftPlan(384), std::invalid_argument);
  EXPECT_THROW(RealFftPlan(4), std::invalid_argument);
  try {
    RealFftPlan bad(384);
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "lane FFT: size 384 is not a power of two >= 8");
  }
}

}  // namespace
