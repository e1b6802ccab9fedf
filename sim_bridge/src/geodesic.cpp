#include "daf/sim/geodesic.hpp"

#include <cmath>
#include <limits>

#include "daf/sim/agent_body.hpp"

namespace daf::sim {

Geodesic::Geodesic(const Scene& scene, double radius, const Eigen::Vector2d& start)
    : scene_(&scene), radius_(radius), start_(start) {
  constexpr double kEps = 1e-6;  // corners just outside the grown boxes
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<Eigen::Vector2d> corners;
  for (const auto& f : scene.furniture)
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector2d c((k & 1 ? f.max.x() + radius : f.min.x() - radius) + (k & 1 ? kEps : -kEps),
                              (k & 2 ? f.max.y() + radius : f.min.y() - radius) + (k & 2 ? kEps : -kEps));
      if (position_free(scene, c, radius)) corners.push_back(c);
    }
  // Dijkstra on the dense visibility graph (tens of nodes: O(n^2) is fine).
  std::vector<double> d(corners.size(), inf);
  std::vector<bool> done(corners.size(), false);
  if (!position_free(scene, start, radius)) {
    dist_ = d;
    nodes_ = corners;
    return;
  }
  for (std::size_t i = 0; i < corners.size(); ++i)
    if (segment_free(scene, start, corners[i], radius)) d[i] = (corners[i] - start).norm();
  for (;;) {
    std::size_t best = corners.size();
    for (std::size_t i = 0; i < corners.size(); ++i)
      if (!done[i] && d[i] < inf && (best == corners.size() || d[i] < d[best])) best = i;
    if (best == corners.size()) break;
    done[best] = true;
    for (std::size_t j = 0; j < corners.size(); ++j) {
      if (done[j]) continue;
      const double via = d[best] + (corners[j] - corners[best]).norm();
      if (via < d[j] && segment_free(scene, corners[best], corners[j], radius)) d[j] = via;
    }
  }
  for (std::size_t i = 0; i < corners.size(); ++i)
    if (d[i] < inf) {
      nodes_.push_back(corners[i]);
      dist_.push_back(d[i]);
    }
}

double Geodesic::distance_to(const Eigen::Vector2d& p) const {
  double best = std::numeric_limits<double>::infinity();
  if (!position_free(*scene_, p, radius_) || !position_free(*scene_, start_, radius_)) return best;
  if (segment_free(*scene_, start_, p, radius_)) return (p - start_).norm();
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    const double via = dist_[i] + (p - nodes_[i]).norm();
    if (via < best && segment_free(*scene_, nodes_[i], p, radius_)) best = via;
  }
  return best;
}

}  // namespace daf::sim
