#pragma once
// Shortest walking distances for the agent's disc in a scene, exactly (no
// grid): the free space is the room shrunk by the radius minus the furniture
// boxes grown by it (agent_body.hpp), a polygonal domain, so a shortest path
// bends only at the grown boxes' corners. Dijkstra over the visibility graph
// of those corners from the start gives the distance to any point.
#include <Eigen/Core>

#include <vector>

#include "daf/sim/scene.hpp"

namespace daf::sim {

class Geodesic {
 public:
  Geodesic(const Scene& scene, double radius, const Eigen::Vector2d& start);
  // Length of the shortest collision-free path from the start, or +inf.
  double distance_to(const Eigen::Vector2d& p) const;

 private:
  const Scene* scene_;
  double radius_;
  Eigen::Vector2d start_;
  std::vector<Eigen::Vector2d> nodes_;  // reachable corners
  std::vector<double> dist_;            // from the start
};

}  // namespace daf::sim
