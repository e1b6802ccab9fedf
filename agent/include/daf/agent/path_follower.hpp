#pragma once
// A path becomes the simulator's discrete actions: face the path point
// `lookahead` m ahead (the first one at least that far, else the last); move
// forward when the heading error is within `tolerance` (half a 30 degree turn,
// so the error after a turn is always within it), else turn towards it.
#include <Eigen/Core>

#include "daf/agent/path_planner.hpp"

namespace daf::agent {

// By number the contract's ActionType (idl/AgentAction.idl).
enum class Move { Forward = 0, Left = 1, Right = 2, Found = 3, TorsoUp = 4, TorsoDown = 5 };

struct AgentState {
  double x = 0, y = 0, yaw = 0;
  Eigen::Vector2d position() const { return {x, y}; }
};

double wrap(double angle);
// Signed angle from the agent's heading to `p` (left positive).
double bearing_to(const AgentState& agent, const Eigen::Vector2d& p);

struct FollowOptions {
  double lookahead = 0.5;
  double tolerance = 16.0 * M_PI / 180;
};

Move follow(const Path& path, const AgentState& agent, const FollowOptions& options = {});
// Turn towards `p`, or nothing when already facing it within `tolerance`.
std::optional<Move> face(const AgentState& agent, const Eigen::Vector2d& p, double tolerance);

}  // namespace daf::agent
