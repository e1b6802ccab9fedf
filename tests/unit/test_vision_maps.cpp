// Back-projection and the fused top-down maps against independent truth:
// points worked out by hand and the simulator's own projection; after an
// exploration run of a real room, the occupancy grid against the room's true
// obstacles (IoU), and object candidates against where the objects lie.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "daf/sim/agent_body.hpp"
#include "daf/sim/episode.hpp"
#include "daf/sim/rgbd_renderer.hpp"
#include "daf/vision/top_down_map.hpp"

namespace daf::vision {
namespace {

CameraPose to_pose(const sim::CameraPose& p) { return {p.position, p.quaternion()}; }
Intrinsics to_k(const sim::CameraModel& c) { return {c.fx(), c.fy(), c.cx(), c.cy()}; }

TEST(BackProjection, PointsByHand) {
  const int n = 101;
  std::vector<float> depth(n * n, 0.0f);
  depth[50 * n + 50] = 2.0f;  // the centre pixel: on the optical axis
  depth[0] = 2.0f;            // the top-left corner
  const Intrinsics k{50.5, 50.5, 50.5, 50.5};
  const CameraPose pose{{1, 2, 1.2}, Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()))};  // facing +y
  const auto pts = back_project({n, n, depth.data()}, k, pose);
  ASSERT_EQ(pts.size(), 2u);  // no return elsewhere
  EXPECT_EQ(pts[0].pixel, 0);
  // Corner: body (1, 50/50.5, 50/50.5); forward is +y, left is -x, up is +z.
  const double s = 50.0 / 50.5;
  EXPECT_NEAR(pts[0].p.x(), 1 - 2 * s, 1e-5);
  EXPECT_NEAR(pts[0].p.y(), 2 + 2, 1e-5);
  EXPECT_NEAR(pts[0].p.z(), 1.2 + 2 * s, 1e-5);
  EXPECT_NEAR(pts[1].p.x(), 1.0, 1e-6);
  EXPECT_NEAR(pts[1].p.y(), 4.0, 1e-6);
  EXPECT_NEAR(pts[1].p.z(), 1.2, 1e-6);
}

TEST(BackProjection, InvertsTheSimulatorsProjection) {
  sim::CameraModel cam;
  cam.width = 300;
  cam.height = 200;
  const auto sp = sim::camera_pose(cam, {3, 1, -2.2});
  std::mt19937 rng(4);
  std::vector<float> depth(300 * 200, 0.0f);
  for (auto& d : depth) d = std::uniform_real_distribution<float>(0.3f, 8.0f)(rng);
  const auto pts = back_project({300, 200, depth.data()}, to_k(cam), to_pose(sp), 7);
  ASSERT_EQ(pts.size(), static_cast<std::size_t>(((300 + 6) / 7) * ((200 + 6) / 7)));
  for (const auto& p : pts) {
    const auto pr = sim::project(cam, sp, p.p.cast<double>());
    EXPECT_NEAR(pr.u, p.pixel % 300 + 0.5, 2e-3);
    EXPECT_NEAR(pr.v, p.pixel / 300 + 0.5, 2e-3);
    EXPECT_NEAR(pr.depth, depth[static_cast<std::size_t>(p.pixel)], 1e-4);
  }
}

// Views from a 1 m lattice of free places, 12 headings each: an exploration.
struct Exploration {
  sim::Scene scene;
  std::vector<sim::RenderObject> objects;
  std::vector<sim::RgbdImage> views;
  std::vector<sim::CameraPose> poses;
  sim::CameraModel camera;
  Exploration() {
    const auto world = sim::EpisodeWorld::load(DAF_SIM_CONFIG_DIR, {"kitchen"});
    scene = sim::make_scene(world.family("kitchen"), 29);
    objects = sim::trial_objects(sim::sample_trial(scene, world.catalog, 12));
    const sim::RgbdRenderer r(scene, objects, sim::scene_look(scene));
    for (double y = 0.5; y < scene.room.size.y(); y += 1.0)
      for (double x = 0.5; x < scene.room.size.x(); x += 1.0) {
        if (!sim::position_free(scene, {x, y}, 0.3)) continue;
        for (int k = 0; k < 12; ++k) {
          poses.push_back(sim::camera_pose(camera, {x, y, k * M_PI / 6}));
          views.push_back(r.render(camera, poses.back()));
        }
      }
  }
  void integrate(TopDownMap& m, std::size_t i) const {
    m.integrate({views[i].width, views[i].height, views[i].depth.data()}, to_k(camera), to_pose(poses[i]), views[i].category.data());
  }
};

const Exploration& exploration() {
  static const Exploration e;
  return e;
}

TEST(TopDownMap, OccupancyMatchesTheTrueMapAfterExploring) {
  const auto& e = exploration();
  ASSERT_GT(e.views.size(), 100u);
  TopDownMap map({}, {e.scene.room.size.x() / 2, e.scene.room.size.y() / 2});
  for (std::size_t i = 0; i < e.views.size(); ++i) e.integrate(map, i);
  // A cell is truly occupied when its square touches a wall's outside or a furniture box.
  const double half = 0.5 * map.config().resolution;
  const Eigen::Vector2d room = e.scene.room.size.head<2>();
  std::size_t inter = 0, uni = 0, known = 0, cells = 0;
  for (int r = 0; r < map.config().cells; ++r)
    for (int c = 0; c < map.config().cells; ++c) {
      const Eigen::Vector2d p = map.centre_of(c, r);
      if (p.x() < -half || p.y() < -half || p.x() > room.x() + half || p.y() > room.y() + half) continue;  // outside the room
      ++cells;
      const auto state = map.occupancy(c, r);
      if (state == kUnknown) continue;
      ++known;
      bool truth = p.x() < half || p.y() < half || p.x() > room.x() - half || p.y() > room.y() - half;
      for (const auto& f : e.scene.furniture)
        truth = truth || ((p.array() > (f.min.array() - half)).all() && (p.array() < (f.max.array() + half)).all());
      const bool pred = state == kOccupied;
      inter += pred && truth;
      uni += pred || truth;
    }
  const double iou = static_cast<double>(inter) / static_cast<double>(uni);
  RecordProperty("occupancy_iou", std::to_string(iou));
  std::printf("occupancy IoU %.3f (%zu / %zu occupied cells) over %zu known of %zu room cells (%zu views)\n", iou, inter, uni, known, cells, e.views.size());
  EXPECT_GE(iou, 0.8);
  EXPECT_GT(static_cast<double>(known), 0.8 * static_cast<double>(cells));  // explored
}

TEST(TopDownMap, OracleCandidatesLieOnTheObjects) {
  const auto& e = exploration();
  TopDownMap map({}, {e.scene.room.size.x() / 2, e.scene.room.size.y() / 2});
  std::vector<std::size_t> seen(e.objects.size(), 0);
  for (std::size_t i = 0; i < e.views.size(); ++i) {
    e.integrate(map, i);
    for (std::size_t o = 0; o < e.objects.size(); ++o) seen[o] += e.views[i].count(e.objects[o].instance);
  }
  const auto cands = map.candidates();
  int found = 0, visible = 0;
  for (std::size_t o = 0; o < e.objects.size(); ++o) {
    if (seen[o] < 50) continue;  // hardly seen: no promise
    ++visible;
    double best = 1e9;
    for (const auto& c : cands)
      if (c.category == e.objects[o].category) best = std::min(best, (c.position - e.objects[o].position).norm());
    EXPECT_LE(best, 0.2) << "object " << o << " (category " << e.objects[o].category << "), " << seen[o] << " pixels";
    found += best <= 0.2;
  }
  std::printf("%d of %d visible objects have a candidate within 0.2 m; %zu candidates\n", found, visible, cands.size());
  EXPECT_GE(visible, 2);
  EXPECT_EQ(found, visible);
  // With true labels there is no candidate away from every object.
  for (const auto& c : cands) {
    double best = 1e9;
    for (const auto& o : e.objects) best = std::min(best, (c.position - o.position).norm());
    EXPECT_LE(best, 0.3) << "a candidate of category " << c.category << " at (" << c.position.x() << ", " << c.position.y() << ")";
  }
}

// A segmenter fairly sure that something is there but unsure of what: every
// object pixel has P(object) 0.8 and 0.4 of it on the true category (other
// pixels 0.2), so no class reaches 0.5. All evidence is then 0.8 times the
// oracle's, so with the evidence threshold scaled alike the candidates are
// the oracle's, at the same places, carrying that uncertainty as their
// category distribution.
TEST(TopDownMap, UnsureCategoriesStillMakeCandidates) {
  const auto& e = exploration();
  const Eigen::Vector2d centre{e.scene.room.size.x() / 2, e.scene.room.size.y() / 2};
  MapConfig scaled;
  scaled.min_object_evidence = 0.8f * scaled.min_object_evidence - 1e-4f;
  TopDownMap sure({}, centre), unsure(scaled, centre);
  std::vector<float> object, category;
  for (std::size_t i = 0; i < e.views.size(); ++i) {
    e.integrate(sure, i);
    const auto& v = e.views[i];
    const std::size_t plane = v.category.size();
    object.assign(plane, 0.2f);
    category.assign(plane * kNumCategories, 0.6f / (kNumCategories - 1));
    for (std::size_t px = 0; px < plane; ++px) {
      const int label = v.category[px];
      if (label < kLabelFirstCategory) continue;
      object[px] = 0.8f;
      category[static_cast<std::size_t>(label - kLabelFirstCategory) * plane + px] = 0.4f;
    }
    const PixelProbabilities probs{object.data(), category.data()};
    unsure.integrate({v.width, v.height, v.depth.data()}, to_k(e.camera), to_pose(e.poses[i]), nullptr, &probs);
  }
  const auto a = sure.candidates(), b = unsure.candidates();
  ASSERT_GE(a.size(), 2u);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(sure.occupancy_cells(), unsure.occupancy_cells());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR((a[i].position - b[i].position).norm(), 0.0, 1e-6);
    EXPECT_EQ(a[i].cells, b[i].cells);
    EXPECT_EQ(b[i].category, a[i].category);
    EXPECT_FLOAT_EQ(a[i].category_prob[static_cast<std::size_t>(a[i].category)], 1.0f);  // sure labels: one-hot
    EXPECT_NEAR(b[i].category_prob[static_cast<std::size_t>(a[i].category)], 0.4, 1e-4);
    float sum = 0;
    for (const float p : b[i].category_prob) sum += p;
    EXPECT_NEAR(sum, 1.0, 1e-4);
  }
}

TEST(TopDownMap, FusionIsOrderFreeAndResets) {
  const auto& e = exploration();
  TopDownMap a({}, {3, 3}), b({}, {3, 3});
  for (std::size_t i = 0; i < 24; ++i) e.integrate(a, i);
  for (std::size_t i = 24; i-- > 0;) e.integrate(b, i);
  EXPECT_EQ(a.occupancy_cells(), b.occupancy_cells());
  EXPECT_EQ(a.semantic_cells(), b.semantic_cells());
  EXPECT_EQ(a.views(), 24u);
  a.reset({3, 3});
  EXPECT_EQ(a.views(), 0u);
  for (auto c : a.occupancy_cells()) ASSERT_EQ(c, kUnknown);
}

// The occupancy confidence is read off a table of the first 128 hit counts
// and is 1 from there on: true only if 1 - exp(-h / 5) rounds to 1 in float
// for every count a cell can reach (two 16-bit counters).
TEST(TopDownMap, HitConfidenceIsTheFormulaAndOneFrom128Hits) {
  for (int h = 0; h < 128; ++h) EXPECT_NEAR(hit_confidence(static_cast<float>(h)), 1.0 - std::exp(-h / 5.0), 1e-7) << h;
  for (int h = 128; h <= 2 * 65535; ++h) ASSERT_EQ(hit_confidence(static_cast<float>(h)), 1.0f) << h;
  EXPECT_LT(hit_confidence(80.0f), 1.0f);  // not 1 much earlier: the table is needed
  // A map's confidence layer takes its values from that table.
  const auto& e = exploration();
  TopDownMap m({}, {3, 3});
  for (std::size_t i = 0; i < 8; ++i) e.integrate(m, i);
  const auto cells = m.occupancy_cells();
  const auto conf = m.occupancy_confidence();
  std::size_t known = 0;
  for (std::size_t i = 0; i < conf.size(); ++i) {
    if (cells[i] == kUnknown) {
      ASSERT_EQ(conf[i], 0.0f) << i;
    } else {
      ASSERT_GT(conf[i], 0.0f) << i;
      ++known;
    }
  }
  EXPECT_GT(known, 100u);
}

// The semantic layers of one pass are those the candidates are made from.
TEST(TopDownMap, ObjectCellsAreTheSemanticLayersAndMakeTheCandidates) {
  const auto& e = exploration();
  TopDownMap m({}, {3, 3});
  for (std::size_t i = 0; i < 24; ++i) e.integrate(m, i);
  const auto objects = m.object_cells();
  std::size_t object_cells = 0;
  for (std::size_t i = 0; i < objects.category.size(); ++i) {
    ASSERT_EQ(objects.category[i] == kNoCategory, objects.share[i] == 0.0f) << i;
    object_cells += objects.category[i] != kNoCategory;
  }
  ASSERT_GT(object_cells, 0u);
  const auto a = m.candidates(objects), b = m.candidates();
  ASSERT_EQ(a.size(), b.size());
  int cells = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].position, b[k].position);
    EXPECT_EQ(a[k].cells, b[k].cells);
    cells += a[k].cells;
  }
  EXPECT_EQ(static_cast<std::size_t>(cells), object_cells);
}

}  // namespace
}  // namespace daf::vision
