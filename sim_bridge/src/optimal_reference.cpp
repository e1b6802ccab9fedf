#include "daf/sim/optimal_reference.hpp"

#include <cmath>
#include <deque>
#include <vector>

#include "daf/sim/geodesic.hpp"

namespace daf::sim {

std::vector<double> headings_from(double yaw, const BodyConfig& body) {
  const int n = std::max(1, static_cast<int>(std::lround(2 * M_PI / body.turn)));
  std::vector<double> h;
  for (int k = 0; k < n; ++k) h.push_back(wrap_angle(yaw + k * body.turn));
  return h;
}

double shortest_path_to_success(const Scene& scene, const BodyConfig& body, const SuccessOracle& oracle,
                                const AgentPose& start, double cell) {
  const Geodesic geo(scene, body.radius, {start.x, start.y});
  const auto headings = headings_from(start.yaw, body);
  const Eigen::Vector2d t = oracle.target().position;
  const double reach = oracle.distance();
  double best = std::numeric_limits<double>::infinity();
  for (double y = std::floor((t.y() - reach) / cell) * cell + 0.5 * cell; y < t.y() + reach; y += cell)
    for (double x = std::floor((t.x() - reach) / cell) * cell + 0.5 * cell; x < t.x() + reach; x += cell) {
      const Eigen::Vector2d p(x, y);
      if ((p - t).norm() >= reach || !position_free(scene, p, body.radius)) continue;
      const double d = geo.distance_to(p);
      if (d < best && oracle.possible_from(p, headings)) best = d;
    }
  return best;
}

int least_actions_to_success(const Scene& scene, const BodyConfig& body, const SuccessOracle& oracle,
                             const AgentPose& start, int max_actions, double cell) {
  const auto headings = headings_from(start.yaw, body);
  const int nh = static_cast<int>(headings.size());
  const int nx = static_cast<int>(std::ceil(scene.room.size.x() / cell)) + 1;
  const int ny = static_cast<int>(std::ceil(scene.room.size.y() / cell)) + 1;
  std::vector<bool> seen(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny) * static_cast<std::size_t>(nh), false);
  auto bin = [&](const Eigen::Vector2d& p, int k) {
    const int ix = std::clamp(static_cast<int>(p.x() / cell), 0, nx - 1), iy = std::clamp(static_cast<int>(p.y() / cell), 0, ny - 1);
    return (static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(ix)) * static_cast<std::size_t>(nh) +
           static_cast<std::size_t>(k);
  };
  struct State {
    Eigen::Vector2d p;
    int k, depth;
  };
  std::deque<State> queue;
  const Eigen::Vector2d s(start.x, start.y);
  seen[bin(s, 0)] = true;
  queue.push_back({s, 0, 0});
  while (!queue.empty()) {
    const State st = queue.front();
    queue.pop_front();
    if (oracle.possible_at({st.p.x(), st.p.y(), headings[static_cast<std::size_t>(st.k)]})) return st.depth + 1;  // + found
    if (st.depth + 2 > max_actions) continue;  // a move, then the claim
    const double yaw = headings[static_cast<std::size_t>(st.k)];
    const Eigen::Vector2d ahead = st.p + body.step * Eigen::Vector2d(std::cos(yaw), std::sin(yaw));
    const State next[3] = {{st.p, (st.k + 1) % nh, st.depth + 1}, {st.p, (st.k + nh - 1) % nh, st.depth + 1}, {ahead, st.k, st.depth + 1}};
    for (int a = 0; a < 3; ++a) {
      if (a == 2 && !segment_free(scene, st.p, ahead, body.radius)) continue;
      const auto b = bin(next[a].p, next[a].k);
      if (seen[b]) continue;
      seen[b] = true;
      queue.push_back(next[a]);
    }
  }
  return -1;
}

OptimalReference optimal_reference(const Scene& scene, const BodyConfig& body, const SuccessOracle& oracle,
                                   const AgentPose& start, int max_actions) {
  OptimalReference r;
  r.shortest_path = shortest_path_to_success(scene, body, oracle, start);
  r.least_actions = least_actions_to_success(scene, body, oracle, start, max_actions);
  return r;
}

}  // namespace daf::sim
