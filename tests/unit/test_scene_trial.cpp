// Rooms, objects, falls and the trial sound of the embedded simulator.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <set>

#include "daf/frames.hpp"
#include "daf/config/config.hpp"
#include "daf/sim/trial.hpp"

namespace {

using namespace daf::sim;

const std::string kConfig = DAF_SIM_CONFIG_DIR;

const RoomFamily& family(const std::string& name) {
  static const RoomFamily kitchen = RoomFamily::load(kConfig + "/kitchen.yaml");
  static const RoomFamily study = RoomFamily::load(kConfig + "/study.yaml");
  return name == "kitchen" ? kitchen : study;
}

const ObjectCatalog& catalog() {
  static const ObjectCatalog c = ObjectCatalog::load(kConfig + "/objects.yaml");
  return c;
}

TEST(Scenes, SixtyFourDistinctValidRooms) {
  std::set<std::vector<double>> sizes;
  for (const char* name : {"kitchen", "study"}) {
    const auto& f = family(name);
    ASSERT_GE(f.instances, 32);
    for (int i = 0; i < f.instances; ++i) {
      const auto s = make_scene(f, i);
      EXPECT_NO_THROW(s.room.validate());
      for (int k = 0; k < 3; ++k) {
        EXPECT_GE(s.room.size[k], f.size_min[k]);
        EXPECT_LE(s.room.size[k], f.size_max[k]);
      }
      sizes.insert({s.room.size.x(), s.room.size.y(), s.room.size.z()});
      EXPECT_GE(s.furniture.size(), 2u) << s.id;
      for (std::size_t a = 0; a < s.furniture.size(); ++a) {
        const auto& fa = s.furniture[a];
        EXPECT_GE(fa.min.x(), 0);
        EXPECT_GE(fa.min.y(), 0);
        EXPECT_LE(fa.max.x(), s.room.size.x() + 1e-9);
        EXPECT_LE(fa.max.y(), s.room.size.y() + 1e-9);
        for (std::size_t b = a + 1; b < s.furniture.size(); ++b) {
          const auto& fb = s.furniture[b];
          const bool apart = fa.max.x() <= fb.min.x() || fb.max.x() <= fa.min.x() || fa.max.y() <= fb.min.y() ||
                             fb.max.y() <= fa.min.y();
          EXPECT_TRUE(apart) << s.id << ": " << fa.type << " overlaps " << fb.type;
        }
      }
    }
  }
  EXPECT_EQ(sizes.size(), 64u);
}

TEST(Scenes, DeterministicAndSplitByInstance) {
  const auto a = make_scene(family("study"), 7), b = make_scene(family("study"), 7);
  EXPECT_EQ(a.room.size, b.room.size);
  ASSERT_EQ(a.furniture.size(), b.furniture.size());
  for (std::size_t i = 0; i < a.furniture.size(); ++i) EXPECT_EQ(a.furniture[i].min, b.furniture[i].min);
  std::set<int> all;
  for (const char* split : {"train", "val", "test"})
    for (const int i : family("kitchen").split_instances(split)) EXPECT_TRUE(all.insert(i).second) << i;
  EXPECT_EQ(all.size(), 32u);
  EXPECT_THROW(family("kitchen").split_instances("bogus"), daf::config::ConfigError);
}

TEST(Scenes, BadFamilyFileNamesTheKey) {
  const std::string path = ::testing::TempDir() + "/bad_family.yaml";
  std::ofstream(path) << "family: x\ninstances: 4\nsplits: {train: [0, 4]}\nsize: {length: [4, 5], width: [4, 5], height: [-1, 3]}\n"
                         "materials: {floor: [Marble], walls: [Marble], ceiling: [Marble]}\nfurniture: []\n";
  try {
    RoomFamily::load(path);
    FAIL();
  } catch (const daf::config::ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": size.height: expected [min, max] with 0 < min <= max");
  }
  std::ofstream(path) << "family: x\ninstances: 4\nsplits: {train: [0, 4]}\nsize: {length: [4, 5], width: [4, 5], height: [2, 3]}\n"
                         "materials: {floor: [Cheese], walls: [Marble], ceiling: [Marble]}\nfurniture: []\n";
  try {
    RoomFamily::load(path);
    FAIL();
  } catch (const daf::config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("materials.floor: unknown material 'Cheese'"), std::string::npos) << e.what();
  }
}

TEST(Objects, ThirtyCategoriesWithMassFromTheirMeshes) {
  const auto& c = catalog();
  ASSERT_EQ(c.categories.size(), 30u);
  EXPECT_EQ(c.categories[12].name, "golf ball");
  std::mt19937_64 rng(3);
  const auto can = c.sample(22, rng);  // soda can: metal
  EXPECT_EQ(can.material, "metal");
  ASSERT_TRUE(can.shape);
  EXPECT_NEAR(can.mass, 8450 * can.shape->volume(), 1e-12);
  EXPECT_EQ(can.extent, can.shape->extent());
  EXPECT_NEAR(can.extent.maxCoeff(), can.size, 1e-6);
  const auto ball = c.sample(12, rng);
  EXPECT_NEAR(ball.mass, 0.0459, 0.003);  // a real golf ball: at most 45.93 g (R&A and USGA rules)
  EXPECT_EQ(size_bucket(0.04), 0);
  EXPECT_EQ(size_bucket(0.12), 2);
  EXPECT_EQ(size_bucket(0.6), 5);
  // Drawing an object takes the same two draws whatever its shape, so a
  // trial's other draws do not depend on how shapes are built.
  std::mt19937_64 a(9), b(9);
  c.sample(9, a);
  b();
  b();
  EXPECT_EQ(a(), b());
}

// Median masses of hollow things against everyday objects weighed on a
// kitchen scale (ranges, not fits): a ceramic mug 250-400 g, a 750 ml glass
// wine bottle 400-900 g, a glass wineglass 120-250 g, a cardboard box of
// 10-30 cm 50-400 g. The mesh's walls, not a fill factor, make them light.
TEST(Objects, HollowThingsWeighWhatTheirRealCounterpartsDo) {
  const auto& c = catalog();
  auto median_mass = [&](int category, const std::string& material, double min_size) {
    std::mt19937_64 rng(11);
    std::vector<double> m;
    while (m.size() < 41) {
      const auto o = c.sample(category, rng);
      if (o.material == material && o.size >= min_size) m.push_back(o.mass);
    }
    std::nth_element(m.begin(), m.begin() + 20, m.end());
    return m[20];
  };
  const double mug = median_mass(9, "ceramic", 0.1), bottle = median_mass(1, "glass", 0.29);
  const double glass = median_mass(29, "glass", 0.19), box = median_mass(4, "cardboard", 0.1);
  EXPECT_GT(mug, 0.15);
  EXPECT_LT(mug, 0.45);
  EXPECT_GT(bottle, 0.35);
  EXPECT_LT(bottle, 0.9);
  EXPECT_GT(glass, 0.1);
  EXPECT_LT(glass, 0.3);
  EXPECT_GT(box, 0.05);
  EXPECT_LT(box, 0.4);
}

TEST(Fall, BouncesFollowFreeFallAndRestitution) {
  Scene s;
  s.room.size = {20, 20, 5};
  FallParams p;
  p.drop = {10, 10};
  p.height = 2.0;
  p.restitution = 0.5;
  const auto r = simulate_fall(s, p);
  ASSERT_GE(r.impacts.size(), 4u);
  EXPECT_NEAR(r.impacts[0].time_s, std::sqrt(2 * 2.0 / 9.81), 1e-12);
  EXPECT_NEAR(r.impacts[0].normal_speed, std::sqrt(2 * 9.81 * 2.0), 1e-12);
  for (std::size_t i = 1; i < r.impacts.size(); ++i) {
    EXPECT_NEAR(r.impacts[i].normal_speed, 0.5 * r.impacts[i - 1].normal_speed, 1e-12);
    EXPECT_NEAR(r.impacts[i].time_s - r.impacts[i - 1].time_s, 2 * r.impacts[i].normal_speed / 9.81, 1e-12);
  }
  EXPECT_LT(r.impacts.back().normal_speed * 0.5, p.min_speed);
  EXPECT_EQ(r.rest, Eigen::Vector2d(10, 10));  // no push: it stays
  // A push towards a wall: it stays inside the room.
  p.drop = {19.5, 10};
  p.push = {2.0, 0};
  const auto w = simulate_fall(s, p);
  EXPECT_LE(w.rest.x(), 20 - p.object_radius);
}

TEST(Trials, RespectTheBenchmarkRules) {
  int same_category = 0, distractors = 0;
  for (std::uint64_t seed = 0; seed < 150; ++seed) {
    const auto scene = make_scene(family(seed % 2 ? "study" : "kitchen"), static_cast<int>(seed % 32));
    const auto t = sample_trial(scene, catalog(), seed);
    EXPECT_GE(t.drop_height, 1.5);
    EXPECT_LE(t.drop_height, 2.8);
    const Eigen::Vector2d agent(t.agent.x, t.agent.y);
    EXPECT_GE((agent - t.drop).norm(), 2.0);
    EXPECT_GE((agent - t.rest()).norm(), 2.0);
    EXPECT_TRUE(scene.is_free(agent, 0.3));
    EXPECT_GE(t.distractors.size(), 2u);
    EXPECT_LE(t.distractors.size(), 7u);
    for (const auto& d : t.distractors) same_category += d.object.category == t.target.category;
    distractors += static_cast<int>(t.distractors.size());
    // Egocentric and global agree through f_r2g.
    const auto back = daf::ego_to_world(t.egocentric(), agent, t.agent.yaw);
    EXPECT_NEAR((back - t.rest()).norm(), 0.0, 1e-9);
  }
  EXPECT_NEAR(static_cast<double>(same_category) / distractors, 0.3 + 0.7 / 30, 0.08);
}

TEST(TrialSound, DeterministicWithSilencesBetweenImpacts) {
  const Hrtf hrtf;
  const auto scene = make_scene(family("kitchen"), 5);
  const auto t = sample_trial(scene, catalog(), 5);
  const auto a = render_trial_sound(t, scene, catalog(), hrtf), b = render_trial_sound(t, scene, catalog(), hrtf);
  ASSERT_EQ(a.interleaved.size(), b.interleaved.size());
  EXPECT_EQ(0, std::memcmp(a.interleaved.data(), b.interleaved.data(), a.interleaved.size() * sizeof(float)));
  ASSERT_GE(t.fall.impacts.size(), 2u);
  // Level (dB re peak) in 10 ms windows: loud just after each impact,
  // and a silence of at least 30 dB down before the second one.
  auto level = [&](double t_s) {
    double e = 0, peak = 0;
    const auto at = static_cast<std::size_t>(t_s * 44100);
    for (std::size_t i = 0; i < a.interleaved.size() / 2; ++i) peak = std::max(peak, std::abs(double(a.interleaved[2 * i])));
    for (std::size_t i = at; i < at + 441 && 2 * i < a.interleaved.size(); ++i) e += double(a.interleaved[2 * i]) * a.interleaved[2 * i];
    return 10 * std::log10(e / 441 + 1e-30) - 20 * std::log10(peak);
  };
  // Impact times are when the object strikes; the ears hear it r / c later.
  const Eigen::Vector3d src(t.fall.impacts[0].position.x(), t.fall.impacts[0].position.y(), 0.5 * t.target.extent.z());
  const double delay = (src - Eigen::Vector3d(t.agent.x, t.agent.y, 1.5)).norm() / 343.0;
  const double first = a.impact_times_s[0] + delay, second = a.impact_times_s[1] + delay;
  EXPECT_GT(level(first + 0.003), -25);
  EXPECT_LT(level(first - 0.05), -100);  // nothing before the object lands
  EXPECT_LT(level(second - 0.012), level(second + 0.003) - 20);
  const auto c = sample_trial(scene, catalog(), 6);
  EXPECT_NE(render_trial_sound(c, scene, catalog(), hrtf).interleaved.size(), a.interleaved.size());
}

}  // namespace
