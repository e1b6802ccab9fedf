#include "daf/sim/agent_body.hpp"

#include <algorithm>
#include <cmath>

namespace daf::sim {
namespace {

// Does the segment a-b enter the open box (lo, hi)? Slab test.
bool segment_enters_box(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  double t0 = 0, t1 = 1;
  const Eigen::Vector2d d = b - a;
  for (int k = 0; k < 2; ++k) {
    if (std::abs(d[k]) < 1e-15) {
      if (a[k] <= lo[k] || a[k] >= hi[k]) return false;
      continue;
    }
    double ta = (lo[k] - a[k]) / d[k], tb = (hi[k] - a[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 >= t1) return false;
  }
  return true;
}

}  // namespace

const char* action_name(Action a) {
  switch (a) {
    case Action::MoveForward: return "move_forward";
    case Action::TurnLeft: return "turn_left";
    case Action::TurnRight: return "turn_right";
    case Action::Found: return "found";
  }
  return "unknown";
}

double wrap_angle(double yaw) {
  yaw = std::remainder(yaw, 2 * M_PI);
  return yaw <= -M_PI ? yaw + 2 * M_PI : yaw;
}

bool position_free(const Scene& scene, const Eigen::Vector2d& p, double r) { return segment_free(scene, p, p, r); }

bool segment_free(const Scene& scene, const Eigen::Vector2d& a, const Eigen::Vector2d& b, double r) {
  const Eigen::Vector2d room = scene.room.size.head<2>();
  for (const auto& p : {a, b})
    if (p.x() < r || p.y() < r || p.x() > room.x() - r || p.y() > room.y() - r) return false;  // the room is convex
  const Eigen::Vector2d grow(r, r);
  for (const auto& f : scene.furniture)
    if (segment_enters_box(a, b, f.min - grow, f.max + grow)) return false;
  return true;
}

MoveResult apply_action(const Scene& scene, const BodyConfig& body, const AgentPose& pose, Action action) {
  MoveResult m;
  m.pose = pose;
  switch (action) {
    case Action::TurnLeft: m.pose.yaw = wrap_angle(pose.yaw + body.turn); break;
    case Action::TurnRight: m.pose.yaw = wrap_angle(pose.yaw - body.turn); break;
    case Action::Found: break;
    case Action::MoveForward: {
      const Eigen::Vector2d from(pose.x, pose.y);
      const Eigen::Vector2d to = from + body.step * Eigen::Vector2d(std::cos(pose.yaw), std::sin(pose.yaw));
      if (!segment_free(scene, from, to, body.radius)) {
        m.collided = true;
        break;
      }
      m.pose.x = to.x();
      m.pose.y = to.y();
      m.travelled = body.step;
      break;
    }
  }
  return m;
}

}  // namespace daf::sim
