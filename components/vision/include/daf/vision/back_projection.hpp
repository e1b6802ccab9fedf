#pragma once
// Depth pixels to world points with the pinhole intrinsics and the camera's
// pose (docs/simulator-contract.md): pixel (u, v) with depth t is at
//   p = c + t * R * (1, (cx - (u + 0.5)) / fx, (cy - (v + 0.5)) / fy)
// in the world, R's columns being the camera body's forward, left and up.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <vector>

namespace daf::vision {

struct Intrinsics {
  double fx = 128, fy = 128, cx = 128, cy = 128;
};

struct CameraPose {
  Eigen::Vector3d position{0, 0, 0};
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
};

struct DepthView {
  int width = 0, height = 0;
  const float* depth = nullptr;  // width * height, m along the optical axis; 0 = no return
};

struct WorldPoint {
  Eigen::Vector3f p;
  std::int32_t pixel;  // v * width + u
};

// Every `stride`-th pixel in both directions with a return (depth > 0 and
// at most max_depth).
std::vector<WorldPoint> back_project(const DepthView& view, const Intrinsics& k, const CameraPose& pose, int stride = 1,
                                     float max_depth = 10.0f);
void back_project(const DepthView& view, const Intrinsics& k, const CameraPose& pose, int stride, float max_depth,
                  std::vector<WorldPoint>& out);

}  // namespace daf::vision
