// The RGB-D renderer against geometry worked out by hand: a box face seen
// square-on has the depth of its plane to 1 mm and exactly the pixels whose
// rays pass through it; the floor's depth follows from the camera's height
// and tilt; objects carry their category and instance labels.
#include <gtest/gtest.h>

#include <cmath>

#include "daf/sim/rgbd_renderer.hpp"

namespace daf::sim {
namespace {

Scene empty_room(double l = 10, double w = 10, double h = 3) {
  Scene s;
  s.id = "test_room";
  s.room.size = {l, w, h};
  return s;
}

SceneLook plain_look(const Scene& s) {
  SceneLook l;
  l.furniture.resize(s.furniture.size());
  return l;
}

CameraModel level_camera(int size, double height) {
  CameraModel c;
  c.width = c.height = size;
  c.mount_height = height;
  c.tilt = 0;
  return c;
}

TEST(Camera, ProjectionInvertsThePixelRays) {
  CameraModel c;
  c.width = 300;
  c.height = 200;
  const auto pose = camera_pose(c, {1.0, 2.0, 0.7});
  for (double u : {0.0, 17.0, 150.0, 299.0})
    for (double v : {0.0, 99.0, 199.0}) {
      const Eigen::Vector3d p = pose.position + 2.5 * (pose.rotation * pixel_direction(c, u, v));
      const auto pr = project(c, pose, p);
      EXPECT_NEAR(pr.u, u + 0.5, 1e-9);
      EXPECT_NEAR(pr.v, v + 0.5, 1e-9);
      EXPECT_NEAR(pr.depth, 2.5, 1e-12);
    }
  // 90 degrees of horizontal field: the image edge is at 45 degrees.
  EXPECT_DOUBLE_EQ(c.fx(), 150.0);
  const auto tilted = camera_pose(c, {0, 0, 0});
  EXPECT_NEAR(tilted.rotation.col(0).z(), -std::sin(c.tilt), 1e-12);  // looks down
  EXPECT_NEAR(tilted.quaternion().norm(), 1.0, 1e-12);
}

TEST(RgbdRenderer, BoxFaceHasItsDepthAndExactlyItsPixels) {
  auto scene = empty_room();
  scene.furniture.push_back({"shelf", {5, 4}, {6, 6}, 2.0});  // face x = 5, y in [4, 6], z in [0, 2]
  const RgbdRenderer r(scene, {}, plain_look(scene));
  const auto cam = level_camera(101, 1.0);
  const auto img = r.render(cam, camera_pose(cam, {2.0, 5.0, 0.0}));  // 3 m in front of the face
  int face = 0, wrong = 0;
  for (int v = 0; v < cam.height; ++v)
    for (int u = 0; u < cam.width; ++u) {
      const auto d = pixel_direction(cam, u, v);
      const double y = 3.0 * d.y(), z = 3.0 * d.z();  // where the ray meets the plane x = 5
      const auto i = static_cast<std::size_t>(v * cam.width + u);
      if (std::abs(std::abs(y) - 1) < 1e-6 || std::abs(std::abs(z) - 1) < 1e-6) continue;  // on an edge
      const bool on_face = std::abs(y) < 1 && std::abs(z) < 1;
      if (on_face) {
        ++face;
        EXPECT_NEAR(img.depth[i], 3.0, 1e-3) << u << "," << v;
      }
      wrong += on_face != (img.category[i] == kLabelFurniture);
      if (on_face) wrong += img.instance[i] != kInstanceFirstFurniture;
    }
  EXPECT_EQ(wrong, 0);
  EXPECT_GT(face, 1000);
  // The centre pixel looks along the axis: exactly 3 m.
  EXPECT_NEAR(img.depth[50 * 101 + 50], 3.0, 1e-4);
}

TEST(RgbdRenderer, FloorDepthFollowsHeightAndTilt) {
  const auto scene = empty_room();
  const RgbdRenderer r(scene, {}, plain_look(scene));
  CameraModel cam;  // 256 x 256, 1.2 m, 30 degrees down
  const AgentPose agent{5.0, 5.0, 0.4};
  const auto pose = camera_pose(cam, agent);
  const auto img = r.render(cam, pose);
  int checked = 0;
  for (int v = 0; v < cam.height; v += 5)
    for (int u = 0; u < cam.width; u += 5) {
      const Eigen::Vector3d w = pose.rotation * pixel_direction(cam, u, v);
      if (w.z() >= -1e-3) continue;
      const double t = cam.mount_height / -w.z();  // meets z = 0
      const Eigen::Vector3d hit = pose.position + t * w;
      if (hit.x() < 0.01 || hit.y() < 0.01 || hit.x() > 9.99 || hit.y() > 9.99) continue;  // a wall first
      const auto i = static_cast<std::size_t>(v * cam.width + u);
      EXPECT_NEAR(img.depth[i], t, 1e-3 * std::max(1.0, t)) << u << "," << v;
      EXPECT_EQ(img.category[i], kLabelBackground);
      ++checked;
    }
  EXPECT_GT(checked, 1000);
}

TEST(RgbdRenderer, ObjectsCarryTheirLabelsAndColoursVary) {
  auto scene = empty_room();
  RenderObject box;
  box.category = 4;  // "box"
  box.instance = kInstanceTarget;
  box.extent = {0.3, 0.2, 0.15};
  box.position = {6.5, 5.0};
  box.look.base = {0.9f, 0.1f, 0.1f};
  RenderObject ball = box;
  ball.category = 12;  // golf ball
  ball.instance = 2;
  ball.extent = {0.043, 0.043, 0.043};
  ball.shape = std::make_shared<const ObjectShape>(primitive_shape(Shape::Sphere, ball.extent));
  ball.position = {6.0, 4.0};
  const RgbdRenderer r(scene, {box, ball}, plain_look(scene));
  CameraModel cam;
  const auto pose = camera_pose(cam, {5.0, 5.0, 0.0});
  const auto img = r.render(cam, pose);
  const auto at = [&](const Eigen::Vector3d& p) {
    const auto pr = project(cam, pose, p);
    EXPECT_TRUE(pr.inside(cam));
    return static_cast<std::size_t>(static_cast<int>(pr.v) * cam.width + static_cast<int>(pr.u));
  };
  const auto i = at(box.centre() + Eigen::Vector3d(0, 0, 0.075));  // middle of the top face
  EXPECT_EQ(img.category[i], kLabelFirstCategory + 4);
  EXPECT_EQ(img.instance[i], kInstanceTarget);
  EXPECT_GT(img.rgb[3 * i], 2 * img.rgb[3 * i + 1]);  // red
  // The top face at z = 0.15: depth is the distance along the optical axis.
  const Eigen::Vector3d top = box.centre() + Eigen::Vector3d(0, 0, 0.075);
  EXPECT_NEAR(img.depth[i], (pose.rotation.transpose() * (top - pose.position)).x(), 0.01);
  const auto j = at(ball.centre());
  EXPECT_EQ(img.category[j], kLabelFirstCategory + 12);
  EXPECT_EQ(img.instance[j], 2);
  EXPECT_GT(img.count(2), 0u);
  EXPECT_LT(img.count(2), 40u);  // a golf ball at 1.4 m is a few pixels
  EXPECT_EQ(r.first_hit(pose.position, box.centre()), kInstanceTarget);
  EXPECT_EQ(r.first_hit(pose.position, pose.position + Eigen::Vector3d(0.5, 0, 0)), -1);
  // Same input, same bytes.
  const auto again = r.render(cam, pose);
  EXPECT_EQ(again.rgb, img.rgb);
  EXPECT_EQ(again.depth, img.depth);
}

TEST(RgbdRenderer, SceneLooksAreStableAndTextured) {
  auto scene = empty_room();
  scene.floor_material = "ParquetOnConcrete";
  const auto a = scene_look(scene), b = scene_look(scene);
  EXPECT_EQ(a.floor.base, b.floor.base);
  EXPECT_EQ(a.floor.pattern, Pattern::Planks);
  const RgbdRenderer r(scene, {}, a);
  CameraModel cam;
  const auto img = r.render(cam, camera_pose(cam, {5, 5, 0}));
  // The bottom rows see the floor only: its planks make the colour vary.
  int lo = 255, hi = 0;
  for (int u = 0; u < cam.width; ++u) {
    const int g = img.rgb[3 * static_cast<std::size_t>((cam.height - 1) * cam.width + u) + 1];
    lo = std::min(lo, g);
    hi = std::max(hi, g);
  }
  EXPECT_GT(hi - lo, 20);
}

// Bands of rows on several threads make the same bytes as one thread, for
// sizes that do not divide into 4-row tiles or into the bands.
TEST(RgbdRenderer, ThreadsMakeTheSameImage) {
  auto scene = empty_room();
  scene.furniture.push_back({"shelf", {5, 4}, {6, 6}, 2.0});
  RenderObject ball;
  ball.category = 12;
  ball.instance = kInstanceTarget;
  ball.extent = {0.2, 0.2, 0.2};
  ball.shape = std::make_shared<const ObjectShape>(primitive_shape(Shape::Sphere, ball.extent));
  ball.position = {3.5, 5.2};
  const RgbdRenderer r(scene, {ball}, scene_look(scene));
  for (const auto& [w, h] : {std::pair{256, 256}, {101, 37}, {9, 3}}) {
    CameraModel cam;
    cam.width = w;
    cam.height = h;
    const auto pose = camera_pose(cam, {2.0, 5.0, 0.3});
    const auto one = r.render(cam, pose);
    for (int threads : {2, 3, 16}) {
      RgbdImage many;
      r.render(cam, pose, many, threads);
      EXPECT_EQ(many.rgb, one.rgb) << w << " x " << h << ", " << threads << " threads";
      EXPECT_EQ(many.depth, one.depth) << w << " x " << h << ", " << threads << " threads";
      EXPECT_EQ(many.instance, one.instance) << w << " x " << h << ", " << threads << " threads";
      EXPECT_EQ(many.category, one.category) << w << " x " << h << ", " << threads << " threads";
    }
  }
  RgbdImage img;
  EXPECT_THROW(r.render(CameraModel{}, camera_pose(CameraModel{}, {2, 5, 0}), img, 0), std::invalid_argument);
}

}  // namespace
}  // namespace daf::sim
