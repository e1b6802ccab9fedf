#include "daf/sim/agent_body.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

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
    case Action::TorsoUp: return "torso_up";
    case Action::TorsoDown: return "torso_down";
  }
  return "unknown";
}

std::optional<Action> action_named(const std::string& name) {
  for (int k = 0; k < kNumActions; ++k)
    if (name == action_name(static_cast<Action>(k))) return static_cast<Action>(k);
  return std::nullopt;
}

void TorsoConfig::validate() const {
  if (!(min_height > 0 && max_height > min_height && max_height < 3))
    throw std::invalid_argument("torso range [" + std::to_string(min_height) + ", " + std::to_string(max_height) +
                                "] m must be non-empty, within (0, 3) m");
  if (!(up > 0)) throw std::invalid_argument("torso up must be positive, got " + std::to_string(up));
  if (!(down > 0)) throw std::invalid_argument("torso down must be positive, got " + std::to_string(down));
}

std::optional<double> torso_height_after(const TorsoConfig& torso, double height, Action action) {
  constexpr double kSlack = 1e-9;  // 1.2 + 0.5 reaches a 1.7 m end
  if (action == Action::TorsoUp) {
    if (height + torso.up > torso.max_height + kSlack) return std::nullopt;
    return std::min(height + torso.up, torso.max_height);
  }
  if (action == Action::TorsoDown) {
    if (height - torso.down < torso.min_height - kSlack) return std::nullopt;
    return std::max(height - torso.down, torso.min_height);
  }
  return height;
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
    case Action::Found:
    case Action::TorsoUp:
    case Action::TorsoDown: break;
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
