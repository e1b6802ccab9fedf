// The simulator's room acoustics against formulas (ISO 3382 procedure,
// Eyring, inverse-square law) and hand-computed cases.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <algorithm>
#include <cstring>
#include <numeric>

#include "daf/sim/image_source.hpp"
#include "daf/sim/room_impulse_response.hpp"
#include "daf/sim/rt60.hpp"

namespace {

using namespace daf::sim;
using Eigen::Vector3d;

TEST(RoomFormulas, SabineAndEyringByHand) {
  const auto room = ShoeboxRoom::uniform_absorption({5, 4, 3}, 0.2);
  // V = 60, S = 94; 0.161 = 24 ln 10 / 343 = 0.16111
  const double k = 24 * std::log(10.0) / 343.0;
  EXPECT_NEAR(sabine_rt60(room, false)[2], k * 60 / (94 * 0.2), 1e-12);
  EXPECT_NEAR(eyring_rt60(room, false)[2], k * 60 / (-94 * std::log(0.8)), 1e-12);
  EXPECT_NEAR(eyring_rt60(room, false)[2], 0.4609, 1e-3);
  // With air at 8 kHz: 4 m V = 4 * 0.0203 * 60 = 4.872 m^2 added.
  EXPECT_NEAR(eyring_rt60(room, true)[6], k * 60 / (-94 * std::log(0.8) + 4.872), 1e-12);
}

TEST(RoomFormulas, MeanAbsorptionWeightsByArea) {
  auto room = ShoeboxRoom::uniform_absorption({5, 4, 3}, 0.0);
  room.absorption[kFloor] = uniform(0.94);  // 20 m^2 of 94
  EXPECT_NEAR(room.mean_absorption()[3], 0.94 * 20 / 94, 1e-12);
  const auto named = ShoeboxRoom::from_materials({5, 4, 3}, "Carpet", "PlasterSmooth", "AcousticCeilingTiles");
  EXPECT_DOUBLE_EQ(named.absorption[kFloor][2], 0.49);
  EXPECT_DOUBLE_EQ(named.absorption[kWallY1][3], 0.03);
  EXPECT_DOUBLE_EQ(named.absorption[kCeiling][0], 0.70);
}

TEST(RoomFormulas, BadInputNamesTheValue) {
  auto bad = ShoeboxRoom::uniform_absorption({5, -4, 3}, 0.2);
  try {
    bad.validate();
    FAIL();
  } catch (const AcousticsError& e) {
    EXPECT_STREQ(e.what(), "room dimension W = -4 m must be a positive number");
  }
  bad.size = {5, std::nan(""), 3};
  EXPECT_THROW(bad.validate(), AcousticsError);
  const auto room = ShoeboxRoom::uniform_absorption({5, 4, 3}, 0.2);
  EXPECT_THROW(room.require_inside({6, 1, 1}, "source"), AcousticsError);
  EXPECT_THROW(material_absorption("Cheese"), AcousticsError);
  EXPECT_THROW(room_impulse_response(room, {1, 1, 1}, {1, 1, 3.5}), AcousticsError);
}

TEST(ImageSources, FirstOrderImagesByHand) {
  const auto room = ShoeboxRoom::uniform_absorption({5, 4, 3}, 0.36);  // beta = 0.8
  const auto imgs = image_sources(room, {1, 2, 1.5}, 1);
  ASSERT_EQ(imgs.size(), 7u);  // the source and one image per surface
  EXPECT_EQ(imgs[0].order, 0);
  EXPECT_EQ(imgs[0].position, Vector3d(1, 2, 1.5));
  std::vector<Vector3d> expected = {{-1, 2, 1.5}, {9, 2, 1.5}, {1, -2, 1.5}, {1, 6, 1.5}, {1, 2, -1.5}, {1, 2, 4.5}};
  for (const auto& e : expected) {
    const auto it = std::find_if(imgs.begin(), imgs.end(), [&](const ImageSource& i) { return (i.position - e).norm() < 1e-12; });
    ASSERT_NE(it, imgs.end()) << e.transpose();
    EXPECT_EQ(it->order, 1);
    EXPECT_NEAR(it->amplitude[3], 0.8, 1e-12);
  }
  // Counts on the lattice |i|+|j|+|k| <= N: 1 + 2N(N+1)(2N+1)/3 ... for N = 3: 63
  EXPECT_EQ(image_sources(room, {1, 2, 1.5}, 2).size(), 25u);
  EXPECT_EQ(image_sources(room, {1, 2, 1.5}, 3).size(), 63u);
}

TEST(BandSplit, WeightsSumToOne) {
  const std::size_t n = 4096;
  std::vector<double> sum(n / 2 + 1, 0.0);
  for (int b = 0; b < kNumBands; ++b) {
    const auto w = band_weights(b, n, 44100);
    for (std::size_t i = 0; i < w.size(); ++i) {
      EXPECT_GE(w[i], 0.0);
      sum[i] += w[i];
    }
  }
  for (const double s : sum) EXPECT_NEAR(s, 1.0, 1e-12);
}

// Energy of the direct-path window of an RIR.
double direct_energy(double distance, bool air) {
  const auto room = ShoeboxRoom::uniform_absorption({20, 20, 10}, 0.5);
  RirOptions o;
  o.order = 0;
  o.late_tail = false;
  o.duration_s = 0.1;
  o.air_absorption = air;
  const auto h = room_impulse_response(room, {2, 10, 5}, {2 + distance, 10, 5}, o);
  return std::inner_product(h.begin(), h.end(), h.begin(), 0.0);
}

TEST(RoomImpulseResponse, DirectLevelFallsSixDbPerDoubling) {
  for (const double d : {1.0, 2.0, 4.0}) {
    const double drop = 10 * std::log10(direct_energy(d, true) / direct_energy(2 * d, true));
    EXPECT_NEAR(drop, 6.0, 0.5) << "from " << d << " m to " << 2 * d << " m";
    // Without air absorption it is the inverse-square law, 20 log10(2) dB, up
    // to the windowed sinc, whose energy varies by < 0.1 dB with the fraction.
    const double dry = 10 * std::log10(direct_energy(d, false) / direct_energy(2 * d, false));
    EXPECT_NEAR(dry, 20 * std::log10(2.0), 0.1);
    EXPECT_GT(drop, dry);  // air takes more over the longer path
  }
}

TEST(RoomImpulseResponse, SameSeedSameBytes) {
  const auto room = ShoeboxRoom::from_materials({6, 5, 3}, "ParquetOnConcrete", "PlasterRough", "AcousticCeilingTiles");
  RirOptions o;
  o.seed = 7;
  const auto a = room_impulse_response(room, {1, 1, 1.2}, {4, 3, 1.6}, o);
  const auto b = room_impulse_response(room, {1, 1, 1.2}, {4, 3, 1.6}, o);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(0, std::memcmp(a.data(), b.data(), a.size() * sizeof(double)));
  o.seed = 8;
  const auto c = room_impulse_response(room, {1, 1, 1.2}, {4, 3, 1.6}, o);
  EXPECT_NE(0, std::memcmp(a.data(), c.data(), a.size() * sizeof(double)));
}

TEST(RoomImpulseResponse, DirectSoundArrivesAtDistanceOverC) {
  const auto room = ShoeboxRoom::uniform_absorption({8, 6, 3}, 0.3);
  RirOptions o;
  o.late_tail = false;
  // Not mid-height: there the floor and ceiling reflections would coincide
  // and together outweigh the direct sound.
  const Vector3d s(1, 1, 1.2), l(4.43, 1, 1.7);
  const auto h = room_impulse_response(room, s, l, o);
  const auto peak = std::max_element(h.begin(), h.end(), [](double x, double y) { return std::abs(x) < std::abs(y); });
  EXPECT_NEAR(static_cast<double>(peak - h.begin()), (s - l).norm() / 343.0 * 44100, 1.0);
}

// ISO 3382 with Eyring as the truth: T30 averaged over 4 source-listener
// pairs within 10 % of Eyring (air included) at 500 Hz, 1 kHz and 2 kHz, for
// 3 room sizes x 3 absorptions.
struct Case {
  Vector3d size;
  double alpha;
};

class Rt60Validation : public ::testing::TestWithParam<Case> {};

TEST_P(Rt60Validation, T30MatchesEyring) {
  const auto [size, alpha] = GetParam();
  const auto room = ShoeboxRoom::uniform_absorption(size, alpha);
  const auto eyring = eyring_rt60(room, true);
  const std::vector<std::pair<Vector3d, Vector3d>> pairs = {
      {size.cwiseProduct(Vector3d(0.2, 0.3, 0.4)), size.cwiseProduct(Vector3d(0.7, 0.6, 0.5))},
      {size.cwiseProduct(Vector3d(0.8, 0.2, 0.3)), size.cwiseProduct(Vector3d(0.3, 0.75, 0.55))},
      {size.cwiseProduct(Vector3d(0.5, 0.85, 0.6)), size.cwiseProduct(Vector3d(0.4, 0.15, 0.45))},
      {size.cwiseProduct(Vector3d(0.15, 0.15, 0.7)), size.cwiseProduct(Vector3d(0.85, 0.8, 0.35))},
  };
  for (const double band : {500.0, 1000.0, 2000.0}) {
    double sum = 0;
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      RirOptions o;
      o.seed = 100 + i;
      o.duration_s = 1.6 * *std::max_element(eyring.begin(), eyring.end());
      const auto h = room_impulse_response(room, pairs[i].first, pairs[i].second, o);
      sum += t30(octave_filter(h, o.sample_rate, band), o.sample_rate);
    }
    const double measured = sum / pairs.size(), expected = eyring[band_index(band)];
    EXPECT_NEAR(measured / expected, 1.0, 0.10) << band << " Hz: T30 " << measured << " s, Eyring " << expected << " s";
    std::printf("room %.1f x %.1f x %.1f alpha %.2f, %4.0f Hz: T30 %.3f s, Eyring %.3f s, ratio %.3f\n", size.x(),
                size.y(), size.z(), alpha, band, measured, expected, measured / expected);
  }
}

// An independent check that needs no tail: image sources alone, to a high
// order, decay as Eyring predicts for uniform absorption (the tail above
// is built to Eyring's rate, so this is what makes that rate credible).
TEST(ImageSources, HighOrderImagesAloneDecayLikeEyring) {
  for (const double alpha : {0.2, 0.4}) {
    const auto room = ShoeboxRoom::uniform_absorption({4, 3.5, 2.6}, alpha);
    const auto eyring = eyring_rt60(room, true);
    RirOptions o;
    o.late_tail = false;
    o.duration_s = 0.62 * eyring[3];  // just past -35 dB (0.583 T60)
    o.order = static_cast<int>(std::ceil(o.duration_s * 343.0 * room.size.cwiseInverse().norm())) + 1;
    ASSERT_LT(o.duration_s * 343.0, complete_image_distance(room, o.order));
    double sum = 0;
    int n = 0;
    for (const auto& [src, lis] : std::vector<std::pair<Vector3d, Vector3d>>{{{1, 1, 1.2}, {3, 2.5, 1.6}},
                                                                            {{3.2, 0.7, 0.9}, {0.8, 2.9, 1.9}}}) {
      const auto h = room_impulse_response(room, src, lis, o);
      sum += t30(octave_filter(h, o.sample_rate, 1000), o.sample_rate);
      ++n;
    }
    const double measured = sum / n;
    std::printf("image sources only, alpha %.1f, 1 kHz: T30 %.3f s, Eyring %.3f s, Sabine %.3f s\n", alpha, measured,
                eyring[3], sabine_rt60(room, true)[3]);
    // A specular shoebox is not a diffuse field, so its decay is not exactly
    // exponential: measured here +10 % (alpha 0.2) and -8 % (alpha 0.4) off
    // Eyring. The bound says the image model and Eyring agree to 15 %.
    EXPECT_NEAR(measured / eyring[3], 1.0, 0.15);
  }
}

INSTANTIATE_TEST_SUITE_P(
    ShoeboxRooms, Rt60Validation,
    ::testing::Values(Case{{4, 4, 2.5}, 0.05}, Case{{4, 4, 2.5}, 0.15}, Case{{4, 4, 2.5}, 0.3},
                      Case{{7, 5, 2.8}, 0.05}, Case{{7, 5, 2.8}, 0.15}, Case{{7, 5, 2.8}, 0.3},
                      Case{{10, 8, 3.2}, 0.05}, Case{{10, 8, 3.2}, 0.15}, Case{{10, 8, 3.2}, 0.3}));

}  // namespace
