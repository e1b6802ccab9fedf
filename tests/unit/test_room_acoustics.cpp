// The simulator's room acoustics against formulas (ISO 3382 procedure,
// Eyring, inverse-square law) and hand-computed cases.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <numeric>
#include <random>
#include <string>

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

namespace {

// Energy of h in [t0, t1) seconds, summed over the rows.
double window_energy(const std::vector<double>& h, double fs, double t0, double t1) {
  double e = 0;
  for (auto i = static_cast<std::size_t>(t0 * fs); i < std::min(h.size(), static_cast<std::size_t>(t1 * fs)); ++i) e += h[i] * h[i];
  return e;
}

// Least-squares slope of y against x.
double slope(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  const double sx = std::accumulate(x.begin(), x.end(), 0.0), sy = std::accumulate(y.begin(), y.end(), 0.0);
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxx += x[i] * x[i];
    sxy += x[i] * y[i];
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

struct TailCase {
  const char* name;
  ShoeboxRoom room;
};

// Two uniform rooms and two of the families' kind, the tail's test rooms.
std::vector<TailCase> tail_cases() {
  return {{"uniform 0.15", ShoeboxRoom::uniform_absorption({4, 3.5, 2.6}, 0.15)},
          {"uniform 0.30", ShoeboxRoom::uniform_absorption({6, 4.5, 2.8}, 0.30)},
          {"kitchen-like", ShoeboxRoom::from_materials({5, 4, 2.7}, "PolishedConcreteOrTile", "PlasterSmooth", "AcousticCeilingTiles")},
          {"study-like", ShoeboxRoom::from_materials({4.5, 3.5, 2.6}, "Carpet", "WoodPanel", "PlasterSmooth")}};
}

}  // namespace

// The hybrid response (image sources to order 3, then the statistical
// tail) against image sources alone to a high order in the same room, where
// both are complete (`dafctl sim rir --no-tail --order N`): per octave band,
// the energy in 50 ms windows from the tail's start, summed over six
// source-listener pairs, and the decay rate fitted to those windows. Nothing
// in the image sources is fitted to the tail.
//
// What holds, and is asserted: the tail starts at the level of the image
// sources it replaces, in uniform and in the families' rooms: the first
// window within 2 dB from 500 Hz to 8 kHz (measured: 1.8 dB at most, part
// of it the images' slower decay inside the window), 5 dB at 125 and 250 Hz
// (measured 4.7 dB: 50 ms hold 6 to 12 periods and a few room modes). A
// tail at twice or half the level would fail. So the direct-to-reverberant
// balance, the range cue, is the image model's. What does not, and is
// printed: later on, the
// specular image sources decay more slowly than the tail (Eyring's diffuse
// field), most in rooms whose absorption sits on one surface (an acoustic
// ceiling over hard walls and floor: 1.7 s against 0.38 s at 1 kHz), since
// a specular ray keeps the direction that meets the absorber least
// (docs/simulator.md, "The late tail").
TEST(RoomImpulseResponse, TailStartsAtTheLevelOfTheImageSources) {
  const auto cases = tail_cases();
  const double c = kSpeedOfSound, fs = 44100, length = 0.25;
  for (const auto& tc : cases) {
    const Vector3d size = tc.room.size;
    const std::vector<std::pair<Vector3d, Vector3d>> pairs = {
        {size.cwiseProduct(Vector3d(0.2, 0.3, 0.4)), size.cwiseProduct(Vector3d(0.7, 0.6, 0.5))},
        {size.cwiseProduct(Vector3d(0.8, 0.2, 0.3)), size.cwiseProduct(Vector3d(0.3, 0.75, 0.55))},
        {size.cwiseProduct(Vector3d(0.5, 0.85, 0.6)), size.cwiseProduct(Vector3d(0.4, 0.15, 0.45))},
        {size.cwiseProduct(Vector3d(0.15, 0.15, 0.7)), size.cwiseProduct(Vector3d(0.85, 0.8, 0.35))},
        {size.cwiseProduct(Vector3d(0.6, 0.4, 0.2)), size.cwiseProduct(Vector3d(0.25, 0.9, 0.6))},
        {size.cwiseProduct(Vector3d(0.9, 0.6, 0.5)), size.cwiseProduct(Vector3d(0.1, 0.35, 0.3))}};
    RirOptions hybrid;
    hybrid.duration_s = length;
    RirOptions images = hybrid;
    images.late_tail = false;
    images.order = static_cast<int>(std::ceil(length * c * size.cwiseInverse().norm())) + 1;
    ASSERT_GE(complete_image_distance(tc.room, images.order), length * c);
    const double start = complete_image_distance(tc.room, hybrid.order) / c;
    std::vector<double> t;
    for (double t0 = start; t0 + 0.05 <= length; t0 += 0.05) t.push_back(t0);
    std::vector<std::vector<double>> h_bands(kNumBands, std::vector<double>(t.size(), 0.0)), i_bands = h_bands;
    for (std::size_t p = 0; p < pairs.size(); ++p) {
      hybrid.seed = 7 + p;
      const auto h = room_impulse_response(tc.room, pairs[p].first, pairs[p].second, hybrid);
      const auto im = room_impulse_response(tc.room, pairs[p].first, pairs[p].second, images);
      for (int b = 0; b < kNumBands; ++b) {
        const auto hb = octave_filter(h, fs, kBandCentres[b]), ib = octave_filter(im, fs, kBandCentres[b]);
        for (std::size_t k = 0; k < t.size(); ++k) {
          h_bands[b][k] += window_energy(hb, fs, t[k], t[k] + 0.05);
          i_bands[b][k] += window_energy(ib, fs, t[k], t[k] + 0.05);
        }
      }
    }
    const auto eyring = eyring_rt60(tc.room, true);
    for (int b = 0; b < kNumBands; ++b) {
      std::vector<double> hd, id;
      std::printf("%-13s %5.0f Hz: tail - images per 50 ms window (dB):", tc.name, kBandCentres[b]);
      for (std::size_t k = 0; k < t.size(); ++k) {
        hd.push_back(10 * std::log10(h_bands[b][k]));
        id.push_back(10 * std::log10(i_bands[b][k]));
        std::printf(" %+5.1f", hd.back() - id.back());
      }
      std::printf("; decay T60 hybrid %.3f s, images %.3f s, Eyring %.3f s\n", -60 / slope(t, hd), -60 / slope(t, id), eyring[b]);
      EXPECT_NEAR(hd[0] - id[0], 0.0, kBandCentres[b] < 500 ? 5.0 : 2.0) << tc.name << ", " << kBandCentres[b] << " Hz";
    }
  }
}

namespace {

// An independent diffuse-field reference: energy particles in the shoebox,
// every reflection Lambertian (scattering 1) with probability `scattering`
// and specular otherwise, each losing (1 - alpha) of the band's energy at a
// hit and the air's share on the way. Returns per band the decay rate of
// the room's total energy (dB per second), fitted where it is 5 to 35 dB
// down. No formula of the simulator's is used.
BandValues traced_decay_db_per_s(const ShoeboxRoom& room, const Vector3d& source, double scattering, int particles,
                                 std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  const double c = kSpeedOfSound, dt = 0.005, t_end = 2.0;
  const auto bins = static_cast<std::size_t>(t_end / dt);
  std::vector<BandValues> energy(bins, BandValues{});
  auto random_unit = [&] {
    const double z = 2 * u(rng) - 1, phi = 2 * M_PI * u(rng), r = std::sqrt(1 - z * z);
    return Vector3d(r * std::cos(phi), r * std::sin(phi), z);
  };
  for (int n = 0; n < particles; ++n) {
    Vector3d p = source, d = random_unit();
    BandValues e;
    e.fill(1.0 / particles);
    double t = 0;
    while (t < t_end && *std::max_element(e.begin(), e.end()) * particles > 1e-6) {
      // The next wall along d: the nearest of the three axis crossings.
      double step = 1e30;
      int axis = 0;
      for (int a = 0; a < 3; ++a) {
        if (d[a] == 0) continue;
        const double s = ((d[a] > 0 ? room.size[a] : 0.0) - p[a]) / d[a];
        if (s < step) step = s, axis = a;
      }
      // The energy in flight, in the bins the flight overlaps.
      const double t_hit = t + step / c;
      for (auto k = static_cast<std::size_t>(t / dt); k < bins && static_cast<double>(k) * dt < t_hit; ++k) {
        const double lo = std::max(t, static_cast<double>(k) * dt), hi = std::min(t_hit, static_cast<double>(k + 1) * dt);
        const double travelled = c * (0.5 * (lo + hi) - t);
        for (int b = 0; b < kNumBands; ++b) energy[k][b] += e[b] * std::exp(-kAirAbsorption[b] * travelled) * (hi - lo);
      }
      for (int b = 0; b < kNumBands; ++b) e[b] *= std::exp(-kAirAbsorption[b] * step);
      p += step * d;
      t = t_hit;
      const int surface = axis == 0 ? (d[0] > 0 ? kWallX1 : kWallX0) : axis == 1 ? (d[1] > 0 ? kWallY1 : kWallY0) : (d[2] > 0 ? kCeiling : kFloor);
      for (int b = 0; b < kNumBands; ++b) e[b] *= 1 - room.absorption[surface][b];
      Vector3d normal = Vector3d::Zero();
      normal[axis] = d[axis] > 0 ? -1 : 1;  // into the room
      if (u(rng) < scattering) {  // Lambert: cosine-weighted about the normal
        Vector3d v;
        do v = random_unit();
        while (v.dot(normal) <= 0);
        const double r = std::sqrt(u(rng));
        const Vector3d tangent = (v - v.dot(normal) * normal).normalized();
        d = (std::sqrt(1 - r * r) * normal + r * tangent).normalized();
      } else {
        d[axis] = -d[axis];
      }
      p[axis] = std::clamp(p[axis], 1e-9, room.size[axis] - 1e-9);
    }
  }
  BandValues rate{};
  for (int b = 0; b < kNumBands; ++b) {
    std::vector<double> t, db;
    const double e0 = energy[0][b];
    for (std::size_t k = 0; k < bins; ++k) {
      const double level = 10 * std::log10(std::max(energy[k][b] / e0, 1e-30));
      if (level <= -5 && level >= -35) {
        t.push_back((static_cast<double>(k) + 0.5) * dt);
        db.push_back(level);
      }
    }
    rate[b] = t.size() > 3 ? slope(t, db) : std::numeric_limits<double>::quiet_NaN();
  }
  return rate;
}

}  // namespace

// The tail's decay against the traced diffuse field, for the same four
// rooms: with every reflection diffuse (scattering 1, the assumption of
// Eyring's formula and of the tail) the tail's T60 is within 15 % of the
// traced one in every band (measured: 0.93 to 1.12, the largest where the
// absorption sits on the ceiling, for which Eyring's area-weighted mean is
// itself an approximation). Printed beside it: scattering 0.2 and 0, to
// show how far towards the specular image model a room with smooth walls
// would ring. The tracer is checked against Kuttruff's formula in the
// uniform rooms (within 3 %; measured 3 % and 7 % above Eyring, as it
// predicts).
TEST(RoomImpulseResponse, TailDecaysAsTheTracedDiffuseField) {
  const auto cases = tail_cases();
  for (const auto& tc : cases) {
    const auto eyring = eyring_rt60(tc.room, true);
    const Vector3d source = tc.room.size.cwiseProduct(Vector3d(0.3, 0.4, 0.5));
    const auto diffuse = traced_decay_db_per_s(tc.room, source, 1.0, 4000, 1);
    const auto some = traced_decay_db_per_s(tc.room, source, 0.2, 4000, 2);
    const auto specular = traced_decay_db_per_s(tc.room, source, 0.0, 4000, 3);
    for (int b = 0; b < kNumBands; ++b) {
      std::printf("%-13s %5.0f Hz: T60 traced, scattering 1: %.3f s, 0.2: %.3f s, 0: %.3f s; Eyring (the tail) %.3f s\n", tc.name,
                  kBandCentres[b], -60 / diffuse[b], -60 / some[b], -60 / specular[b], eyring[b]);
      EXPECT_NEAR(eyring[b] / (-60 / diffuse[b]), 1.0, 0.15) << tc.name << ", " << kBandCentres[b] << " Hz";
      // The tracer itself against Kuttruff's diffuse-field formula for
      // uniform absorption, which corrects Eyring for the spread of free
      // paths: T = 0.161 V / (-S ln(1 - a) (1 + g2 / 2 ln(1 - a)) + 4 m V),
      // g2 = 0.4 (H. Kuttruff, Room Acoustics, 5th ed., 2009, section 5.3).
      if (std::string(tc.name).rfind("uniform", 0) == 0) {
        const double a = tc.room.absorption[0][b], ln = std::log(1 - a);
        const double v = tc.room.volume(), area = tc.room.surface_area();
        const double kuttruff = 24 * std::log(10.0) / kSpeedOfSound * v / (-area * ln * (1 + 0.2 * ln) + 4 * kAirAbsorption[b] * v);
        EXPECT_NEAR((-60 / diffuse[b]) / kuttruff, 1.0, 0.03) << tc.name << ", " << kBandCentres[b] << " Hz";
      }
    }
  }
}
