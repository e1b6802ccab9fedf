#pragma once
// The one conversion between the egocentric and the world frame (the
// paper's f_r2g). World: x, y on the floor, yaw counter-clockwise from +x.
// Egocentric: x forward, y left, at the agent's position.
#include <Eigen/Core>

#include <cmath>

namespace daf {

// An agent's pose on the floor: its world position and heading (radians,
// counter-clockwise from +x). The one pose type of the libraries; messages
// carry it as daf_msgs::Pose2D.
struct AgentPose {
  double x = 0, y = 0, yaw = 0;
};

// f_r2g: egocentric point -> world, for an agent at `agent` with heading `yaw`.
inline Eigen::Vector2d ego_to_world(const Eigen::Vector2d& ego, const Eigen::Vector2d& agent, double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {agent.x() + c * ego.x() - s * ego.y(), agent.y() + s * ego.x() + c * ego.y()};
}

// The inverse of ego_to_world.
inline Eigen::Vector2d world_to_ego(const Eigen::Vector2d& world, const Eigen::Vector2d& agent, double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  const Eigen::Vector2d d = world - agent;
  return {c * d.x() + s * d.y(), -s * d.x() + c * d.y()};
}

// The same, for an agent at `pose`.
inline Eigen::Vector2d ego_to_world(const Eigen::Vector2d& ego, const AgentPose& pose) {
  return ego_to_world(ego, {pose.x, pose.y}, pose.yaw);
}
inline Eigen::Vector2d world_to_ego(const Eigen::Vector2d& world, const AgentPose& pose) {
  return world_to_ego(world, {pose.x, pose.y}, pose.yaw);
}

}  // namespace daf
