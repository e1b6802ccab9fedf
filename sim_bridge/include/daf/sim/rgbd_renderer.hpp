#pragma once
// RGB-D views of a scene by ray tracing (Embree): one primary ray per pixel
// through the pinhole of camera.hpp, in 4 x 4 packets. The first hit gives
// the depth along the optical axis (float32, m; 0 where nothing is hit),
// the category and instance labels, and a shaded colour: the surface's
// procedural albedo (appearance.hpp) lit by the room's lamp (Lambert plus a
// Blinn-Phong highlight, inverse-square falloff) and an ambient term. No
// shadows or inter-reflections: the ambient term stands for the latter.
//
// Labels (RgbdFrame.category): 0 background (floor, walls, ceiling),
// 1 furniture, 2 + c for object category c (0..29). Instance ids
// (RgbdFrame.instance): 0 for the room, 1 for the target, 2.. for the
// distractors, 1000 + i for furniture piece i.
#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <vector>

#include "daf/sim/appearance.hpp"
#include "daf/sim/camera.hpp"
#include "daf/sim/object_catalog.hpp"
#include "daf/sim/object_shape.hpp"
#include "daf/sim/scene.hpp"
#include "daf/sim/worker_pool.hpp"

namespace daf::sim {

constexpr std::uint8_t kLabelBackground = 0;
constexpr std::uint8_t kLabelFurniture = 1;
constexpr std::uint8_t kLabelFirstCategory = 2;
constexpr int kNumLabels = kLabelFirstCategory + kNumCategories;
constexpr std::uint16_t kInstanceRoom = 0;
constexpr std::uint16_t kInstanceTarget = 1;
constexpr std::uint16_t kInstanceFirstFurniture = 1000;

// An object on the floor as the camera sees it: each part of its shape is
// drawn in its tone of the object's look, all with the object's labels.
struct RenderObject {
  int category = 0;
  std::uint16_t instance = kInstanceTarget;
  std::shared_ptr<const ObjectShape> shape;  // null: a box filling `extent`
  Eigen::Vector3d extent{0.1, 0.1, 0.1};  // bounding box: length, depth, height (m)
  Eigen::Vector2d position{0, 0};         // centre on the floor, world frame
  double yaw = 0;                         // of the length axis, rad
  SurfaceLook look;

  Eigen::Vector3d centre() const { return {position.x(), position.y(), 0.5 * extent.z()}; }
};

// How a room looks: fixed by the scene alone, so a room looks the same in
// every episode.
struct SceneLook {
  SurfaceLook floor, walls, ceiling;
  std::vector<SurfaceLook> furniture;  // one per Scene::furniture
  Lighting lighting;
};
SceneLook scene_look(const Scene& scene);

struct RgbdImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;        // width * height * 3, row-major, top row first
  std::vector<float> depth;             // width * height, m along the optical axis, 0 = no return
  std::vector<std::uint8_t> category;   // width * height labels
  std::vector<std::uint16_t> instance;  // width * height instance ids

  std::size_t count(std::uint16_t instance_id) const;
};

class RgbdRenderer {
 public:
  // Throws std::runtime_error when Embree fails.
  RgbdRenderer(const Scene& scene, const std::vector<RenderObject>& objects, const SceneLook& look);
  ~RgbdRenderer();
  RgbdRenderer(const RgbdRenderer&) = delete;
  RgbdRenderer& operator=(const RgbdRenderer&) = delete;

  RgbdImage render(const CameraModel& camera, const CameraPose& pose) const;
  // Into `out`, reusing its buffers (no allocation once sized), on `threads`
  // threads (the caller's and threads - 1 more); the image does not depend
  // on the count. Throws std::invalid_argument for threads < 1.
  void render(const CameraModel& camera, const CameraPose& pose, RgbdImage& out, int threads = 1) const;
  // The same on a persistent pool's threads (null: the caller's alone).
  void render(const CameraModel& camera, const CameraPose& pose, RgbdImage& out, WorkerPool* pool) const;

  // Instance id of the first surface on the segment from `from` to `to`
  // (0 < t < 1), or -1 when the segment is clear.
  int first_hit(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace daf::sim
