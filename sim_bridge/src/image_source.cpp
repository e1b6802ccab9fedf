#include "daf/sim/image_source.hpp"

#include <cmath>
#include <cstdlib>

namespace daf::sim {
namespace {

// One axis: coordinate (1 - 2q) s + 2 m L of the image, |m - q| reflections on
// the wall at 0 and |m| on the wall at L.
struct AxisImage {
  double coordinate;
  int hits_low;
  int hits_high;
};

std::vector<AxisImage> axis_images(double s, double length, int max_order) {
  std::vector<AxisImage> out;
  for (int m = -max_order; m <= max_order; ++m)
    for (int q = 0; q <= 1; ++q) {
      const int low = std::abs(m - q), high = std::abs(m);
      if (low + high <= max_order) out.push_back({(1 - 2 * q) * s + 2 * m * length, low, high});
    }
  return out;
}

}  // namespace

std::vector<ImageSource> image_sources(const ShoeboxRoom& room, const Eigen::Vector3d& source, int max_order) {
  BandValues beta[kNumSurfaces];
  for (int s = 0; s < kNumSurfaces; ++s)
    for (int b = 0; b < kNumBands; ++b) beta[s][b] = std::sqrt(1 - room.absorption[s][b]);
  const auto xs = axis_images(source.x(), room.size.x(), max_order);
  const auto ys = axis_images(source.y(), room.size.y(), max_order);
  const auto zs = axis_images(source.z(), room.size.z(), max_order);
  std::vector<ImageSource> out;
  for (const auto& x : xs)
    for (const auto& y : ys)
      for (const auto& z : zs) {
        const int order = x.hits_low + x.hits_high + y.hits_low + y.hits_high + z.hits_low + z.hits_high;
        if (order > max_order) continue;
        ImageSource img;
        img.position = {x.coordinate, y.coordinate, z.coordinate};
        img.order = order;
        for (int b = 0; b < kNumBands; ++b)
          img.amplitude[b] = std::pow(beta[kWallX0][b], x.hits_low) * std::pow(beta[kWallX1][b], x.hits_high) *
                             std::pow(beta[kWallY0][b], y.hits_low) * std::pow(beta[kWallY1][b], y.hits_high) *
                             std::pow(beta[kFloor][b], z.hits_low) * std::pow(beta[kCeiling][b], z.hits_high);
        out.push_back(img);
      }
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.order < b.order; });
  return out;
}

double complete_image_distance(const ShoeboxRoom& room, int max_order) {
  const Eigen::Vector3d inv = room.size.cwiseInverse();
  return max_order / inv.norm();
}

}  // namespace daf::sim
