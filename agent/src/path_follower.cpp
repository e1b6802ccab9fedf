#include "daf/agent/path_follower.hpp"

#include <cmath>
#include <optional>

namespace daf::agent {

double wrap(double a) {
  a = std::remainder(a, 2 * M_PI);
  return a <= -M_PI ? a + 2 * M_PI : a;
}

double bearing_to(const AgentState& s, const Eigen::Vector2d& p) {
  const Eigen::Vector2d d = p - s.position();
  return wrap(std::atan2(d.y(), d.x()) - s.yaw);
}

std::optional<Move> face(const AgentState& s, const Eigen::Vector2d& p, double tolerance) {
  const double b = bearing_to(s, p);
  if (std::abs(b) <= tolerance) return std::nullopt;
  return b > 0 ? Move::Left : Move::Right;
}

Move follow(const Path& path, const AgentState& s, const FollowOptions& o) {
  Eigen::Vector2d aim = path.points.back();
  for (const auto& p : path.points)
    if ((p - s.position()).norm() >= o.lookahead) {
      aim = p;
      break;
    }
  return face(s, aim, o.tolerance).value_or(Move::Forward);
}

}  // namespace daf::agent
