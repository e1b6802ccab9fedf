// Binaural cues of the simulator against the measured facts of the MIT KEMAR
// set: interaural time and level differences for a source to one side, and
// equal ears for a source straight ahead.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "daf/sim/binaural_rir.hpp"

namespace {

using namespace daf::sim;
using Eigen::Vector3d;

const Hrtf& kemar() {
  static const Hrtf h;
  return h;
}

// Anechoic-like: a big absorbing room, direct path only.
BinauralRir direct(const Vector3d& offset_in_world, double yaw) {
  const auto room = ShoeboxRoom::uniform_absorption({30, 30, 10}, 0.99);
  RirOptions o;
  o.order = 0;
  o.late_tail = false;
  o.duration_s = 0.05;
  const Vector3d listener(15, 15, 1.6);
  return binaural_room_impulse_response(room, listener + offset_in_world, listener, yaw, kemar(), o);
}

double energy_db(const std::vector<double>& x) {
  return 10 * std::log10(std::inner_product(x.begin(), x.end(), x.begin(), 0.0));
}

// Lag (samples) of `b` behind `a` at the cross-correlation peak, |lag| <= 60.
int lag(const std::vector<double>& a, const std::vector<double>& b) {
  int best = 0;
  double peak = -1e300;
  for (int l = -60; l <= 60; ++l) {
    double s = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      const long j = static_cast<long>(i) + l;
      if (j >= 0 && j < static_cast<long>(b.size())) s += a[i] * b[static_cast<std::size_t>(j)];
    }
    if (s > peak) {
      peak = s;
      best = l;
    }
  }
  return best;
}

TEST(Binaural, SourceToTheLeftReachesTheLeftEarFirstAndLouder) {
  const auto h = direct({0, 2, 0}, 0.0);  // yaw 0 looks along +x: +y is the left
  const double itd_ms = lag(h.left, h.right) / 44.1;
  const double ild_db = energy_db(h.left) - energy_db(h.right);
  std::printf("source 90 deg left: right ear later by %.3f ms, left louder by %.1f dB\n", itd_ms, ild_db);
  EXPECT_GE(itd_ms, 0.6);
  EXPECT_LE(itd_ms, 0.75);
  EXPECT_GT(ild_db, 6.0);
}

TEST(Binaural, YawTurnsTheScene) {
  // The same world source, the listener turned to face it: now straight ahead.
  const auto side = direct({0, 2, 0}, M_PI / 2);
  const double ild_db = energy_db(side.left) - energy_db(side.right);
  EXPECT_NEAR(ild_db, 0.0, 1.0);
  // Turned the other way, the source is on the right.
  const auto right = direct({0, 2, 0}, M_PI);
  EXPECT_GT(energy_db(right.right) - energy_db(right.left), 6.0);
  EXPECT_LT(lag(right.left, right.right), 0);
}

TEST(Binaural, SourceStraightAheadGivesEqualEars) {
  const auto h = direct({2, 0, 0}, 0.0);
  EXPECT_NEAR(energy_db(h.left), energy_db(h.right), 1.0);
  EXPECT_EQ(lag(h.left, h.right), 0);
}

TEST(Binaural, TailIsDecorrelatedBetweenEars) {
  const auto room = ShoeboxRoom::uniform_absorption({6, 5, 3}, 0.15);
  RirOptions o;
  const auto h = binaural_room_impulse_response(room, {1, 1, 1.2}, {4, 3, 1.6}, 0.3, kemar(), o);
  // Correlation coefficient over the late part (after 100 ms).
  const std::size_t from = 4410;
  double ll = 0, rr = 0, lr = 0;
  for (std::size_t i = from; i < h.left.size(); ++i) {
    ll += h.left[i] * h.left[i];
    rr += h.right[i] * h.right[i];
    lr += h.left[i] * h.right[i];
  }
  EXPECT_LT(std::abs(lr / std::sqrt(ll * rr)), 0.1);
}

TEST(Binaural, UnreadableSofaFileIsANamedError) {
  try {
    Hrtf h("/nonexistent/file.sofa");
    FAIL();
  } catch (const AcousticsError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("/nonexistent/file.sofa: cannot read", 0), 0u) << e.what();
  }
}

}  // namespace
