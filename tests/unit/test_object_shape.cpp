// Procedural object shapes against independent truths: a lathe's volume is
// Pappus' theorem (with each circle a regular polygon), an extrusion's is
// the shoelace area times its length; every part of every form is closed
// and outward; the silhouette of a golf ball from above fills pi/4 of its
// bounding square; a fork seen from above shows the floor between its tines.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "daf/sim/object_catalog.hpp"
#include "daf/sim/object_shape.hpp"
#include "daf/sim/rgbd_renderer.hpp"

namespace daf::sim {
namespace {

using V2 = Eigen::Vector2f;

double polygon_factor(int n) { return n * std::sin(2 * M_PI / n) / (2 * M_PI); }

TEST(TriangleMesh, LatheVolumeIsPappusOverARegularPolygon) {
  for (int n : {3, 8, 24, 64}) {
    const auto cylinder = lathe_mesh({{0, 0}, {2, 0}, {2, 3}, {0, 3}}, n);
    EXPECT_TRUE(cylinder.is_closed());
    EXPECT_NEAR(cylinder.volume(), M_PI * 4 * 3 * polygon_factor(n), 1e-5);
    // A washer: the rectangle [1, 1.5] x [0, 0.2] revolved, area 0.1 at radius 1.25.
    const auto washer = lathe_mesh({{1, 0}, {1.5f, 0}, {1.5f, 0.2f}, {1, 0.2f}}, n);
    EXPECT_TRUE(washer.is_closed());
    EXPECT_NEAR(washer.volume(), 2 * M_PI * 0.1 * 1.25 * polygon_factor(n), 1e-6);
  }
  // A cone, apex on the axis: (1/3) pi r^2 h.
  EXPECT_NEAR(lathe_mesh({{0, 0}, {1, 0}, {0, 2}}, 256).volume(), M_PI * 2 / 3 * polygon_factor(256), 1e-5);
}

TEST(TriangleMesh, VesselIsAClosedShellOfItsWallThickness) {
  // A cylindrical cup of radius 1, height 2, wall 0.05: its volume is the
  // outer cylinder less the inner (radius 0.95 from z = 0.05 to 2).
  const auto m = lathe_mesh(vessel_profile({{0, 0}, {1, 0}, {1, 2}}, 0.05f), 512);
  EXPECT_TRUE(m.is_closed());
  const double expected = M_PI * (1.0 * 2 - 0.95 * 0.95 * 1.95);
  EXPECT_NEAR(m.volume(), expected * polygon_factor(512), 1e-3 * expected);
}

TEST(TriangleMesh, ExtrusionOfAConcaveOutlineHasShoelaceVolume) {
  // A comb: three teeth on a spine, concave at every gap.
  const std::vector<V2> comb{{0, 0}, {5, 0}, {5, 3}, {4, 3}, {4, 1}, {3, 1}, {3, 3}, {2, 3}, {2, 1}, {1, 1}, {1, 3}, {0, 3}};
  EXPECT_DOUBLE_EQ(polygon_area(comb), 5 + 3 * 2);
  const auto tris = triangulate(comb);
  ASSERT_EQ(tris.size(), comb.size() - 2);
  double area = 0;
  for (const auto& t : tris) {
    const V2 a = comb[t[0]], b = comb[t[1]], c = comb[t[2]];
    const double s = 0.5 * ((b - a).x() * (c - a).y() - (b - a).y() * (c - a).x());
    EXPECT_GE(s, -1e-9);
    area += s;
  }
  EXPECT_NEAR(area, 11, 1e-9);
  const auto m = extrusion_mesh(comb, 0.5f, 0.75f);
  EXPECT_TRUE(m.is_closed());
  EXPECT_NEAR(m.volume(), 11 * 0.25, 1e-6);
  const auto box = box_mesh({-1, -2, 0}, {1, 2, 3});
  EXPECT_NEAR(box.volume(), 24, 1e-6);
  EXPECT_NEAR(box.area(), 2 * (8 + 6 + 12), 1e-5);
}

TEST(TriangleMesh, BadOutlinesAreRefused) {
  EXPECT_THROW(triangulate({{0, 0}, {1, 1}, {1, 0}, {0, 1}}), std::invalid_argument);  // a bow tie
  EXPECT_THROW(triangulate({{0, 0}, {0, 1}, {1, 0}}), std::invalid_argument);          // clockwise
  EXPECT_THROW(lathe_mesh({{0, 0}, {1, 0}, {1, 1}, {-0.5f, 1}}), std::invalid_argument);  // r < 0
  EXPECT_THROW(extrusion_mesh({{0, 0}, {1, 0}, {0, 1}}, 1, 1), std::invalid_argument);
  EXPECT_FALSE(is_simple_polygon({{0, 0}, {2, 0}, {2, 2}, {1, -1}, {0, 2}}));
  EXPECT_TRUE(is_simple_polygon({{0, 0}, {2, 0}, {2, 2}, {1, 1}, {0, 2}}));
}

TEST(ObjectShape, EveryFormIsClosedRestsOnTheFloorAndHasItsSize) {
  ASSERT_EQ(shape_forms().size(), static_cast<std::size_t>(kNumCategories));
  for (const auto& form : shape_forms())
    for (std::uint64_t seed = 0; seed < 60; ++seed) {
      const double size = 0.05 + 0.005 * static_cast<double>(seed);
      SCOPED_TRACE(form + " seed " + std::to_string(seed));
      ObjectShape s;
      ASSERT_NO_THROW(s = build_shape(form, size, seed));
      ASSERT_FALSE(s.parts.empty());
      for (const auto& p : s.parts) ASSERT_TRUE(p.mesh.is_closed());
      const Eigen::Vector3d e = s.extent();
      EXPECT_NEAR(e.maxCoeff(), size, 1e-5 * size);
      EXPECT_GE(e.x(), e.y() - 1e-6 * size);
      Eigen::AlignedBox3f b;
      for (const auto& p : s.parts) b.extend(p.mesh.bounds());
      EXPECT_NEAR(b.min().z(), 0, 1e-5 * size);
      EXPECT_NEAR(b.center().x(), 0, 1e-5 * size);
      EXPECT_NEAR(b.center().y(), 0, 1e-5 * size);
      EXPECT_GT(s.volume(), 0);
      EXPECT_LT(s.volume(), e.prod());
    }
}

TEST(ObjectShape, InstancesVaryAndRepeat) {
  for (const auto& form : shape_forms()) {
    if (form == "golf_ball" || form == "soda_can") continue;  // standard sizes: a ball is a ball, a can a can
    // Proportions: the volume at one size spreads by more than 10 %.
    double lo = 1e9, hi = 0;
    for (std::uint64_t seed = 0; seed < 20; ++seed) {
      ObjectShape s;
      ASSERT_NO_THROW(s = build_shape(form, 0.2, seed)) << form << " seed " << seed;
      lo = std::min(lo, s.volume());
      hi = std::max(hi, s.volume());
    }
    EXPECT_GT(hi / lo, 1.1) << form << ": its instances hardly differ";
    const auto a = build_shape(form, 0.2, 7), b = build_shape(form, 0.2, 7);
    EXPECT_EQ(a.volume(), b.volume()) << form;
  }
  EXPECT_THROW(build_shape("teapot", 0.2, 1), std::invalid_argument);
  EXPECT_THROW(build_shape("cup", 0, 1), std::invalid_argument);
}

// Object pixels of a straight-down view from 20 m with a narrow field, so
// that perspective is negligible (the object's height is under 2 % of the
// distance), against the pixels its bounding box covers.
struct TopView {
  std::size_t object = 0;
  double footprint_pixels = 0;
};
TopView top_view(const std::shared_ptr<const ObjectShape>& shape) {
  Scene scene;
  scene.id = "top";
  scene.room.size = {4, 4, 30};
  RenderObject o;
  o.shape = shape;
  o.extent = shape->extent();
  o.position = {2, 2};
  const RgbdRenderer r(scene, {o}, SceneLook{});
  CameraModel cam;
  cam.width = cam.height = 401;
  const double h = 20;
  cam.horizontal_fov = 2 * std::atan(0.25 / h);
  CameraPose pose;
  pose.position = {2, 2, h};
  pose.rotation.col(0) = Eigen::Vector3d(0, 0, -1);  // forward: down
  pose.rotation.col(1) = Eigen::Vector3d(0, 1, 0);   // left
  pose.rotation.col(2) = Eigen::Vector3d(1, 0, 0);   // up in the image: +x
  const auto img = r.render(cam, pose);
  const double per_m = cam.fx() / (h - 0.5 * o.extent.z());
  return {img.count(kInstanceTarget), o.extent.x() * o.extent.y() * per_m * per_m};
}

TEST(ObjectShape, SilhouettesFromAbove) {
  // A ball's outline fills pi/4 of its bounding square (less the 32-gon's
  // shortfall); a box fills all of its own.
  const auto ball = top_view(std::make_shared<const ObjectShape>(build_shape("golf_ball", 0.3, 1)));
  EXPECT_NEAR(static_cast<double>(ball.object) / ball.footprint_pixels, M_PI / 4 * polygon_factor(32), 0.02);
  const auto box = top_view(std::make_shared<const ObjectShape>(primitive_shape(Shape::Box, {0.3, 0.2, 0.1})));
  EXPECT_NEAR(static_cast<double>(box.object) / box.footprint_pixels, 1.0, 0.02);
}

TEST(ObjectShape, AForkShowsTheFloorBetweenItsTines) {
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    const auto fork = build_shape("fork", 0.2, seed);
    Scene scene;
    scene.id = "fork";
    scene.room.size = {2, 2, 2};
    RenderObject o;
    o.shape = std::make_shared<const ObjectShape>(fork);
    o.extent = fork.extent();
    o.position = {1, 1};
    const RgbdRenderer r(scene, {o}, SceneLook{});
    // Across the fork near its tines' ends (x = +length/2 less 1 mm; the
    // tines may point either way along x, so both ends are tried).
    int best = 0;
    for (double end : {1.0, -1.0}) {
      int runs = 0;
      bool on = false;
      for (int k = 0; k <= 400; ++k) {
        const double y = 1 - 0.6 * o.extent.y() + 1.2 * o.extent.y() * k / 400.0;
        const double x = 1 + end * (0.5 * o.extent.x() - 0.001);
        const bool hit = r.first_hit({x, y, 0.5}, {x, y, -0.01}) == kInstanceTarget;
        if (hit && !on) ++runs;
        on = hit;
      }
      best = std::max(best, runs);
    }
    EXPECT_TRUE(best == 3 || best == 4) << "seed " << seed << ": " << best << " tines seen";
  }
}

}  // namespace
}  // namespace daf::sim
