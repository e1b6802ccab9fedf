#include "daf/vision/back_projection.hpp"

namespace daf::vision {

std::vector<WorldPoint> back_project(const DepthView& view, const Intrinsics& k, const CameraPose& pose, int stride,
                                     float max_depth) {
  std::vector<WorldPoint> out;
  back_project(view, k, pose, stride, max_depth, out);
  return out;
}

void back_project(const DepthView& view, const Intrinsics& k, const CameraPose& pose, int stride, float max_depth,
                  std::vector<WorldPoint>& out) {
  out.clear();
  stride = std::max(1, stride);
  const Eigen::Matrix3f R = pose.orientation.normalized().toRotationMatrix().cast<float>();
  const Eigen::Vector3f c = pose.position.cast<float>();
  const float ifx = static_cast<float>(1.0 / k.fx), ify = static_cast<float>(1.0 / k.fy);
  const float cx = static_cast<float>(k.cx), cy = static_cast<float>(k.cy);
  for (int v = 0; v < view.height; v += stride) {
    const float dz = (cy - (static_cast<float>(v) + 0.5f)) * ify;
    // Per row: R * (1, dy, dz) = (R0 + dz R2) + dy R1.
    const Eigen::Vector3f row = R.col(0) + dz * R.col(2);
    for (int u = 0; u < view.width; u += stride) {
      const int i = v * view.width + u;
      const float t = view.depth[i];
      if (!(t > 0.0f) || t > max_depth) continue;
      const float dy = (cx - (static_cast<float>(u) + 0.5f)) * ifx;
      out.push_back({c + t * (row + dy * R.col(1)), i});
    }
  }
}

}  // namespace daf::vision
