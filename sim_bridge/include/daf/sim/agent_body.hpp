#pragma once
// The agent's body on the floor: a disc that moves forward 0.25 m or turns
// 30 degrees per action (the benchmark's actions, Gan et al., CVPR 2022). A move that would take the
// disc into a wall or a piece of furniture does not happen and is reported
// as a collision. Obstacles are the room's walls and its furniture boxes;
// the small objects on the floor do not block (the real robot pushes them).
// For the collision test the disc is taken as its bounding square, so the
// free space is the room shrunk by the radius minus the furniture boxes
// grown by it: the same free space the shortest paths use (geodesic.hpp).
#include <Eigen/Core>

#include "daf/sim/scene.hpp"
#include "daf/sim/trial.hpp"

namespace daf::sim {

enum class Action { MoveForward = 0, TurnLeft = 1, TurnRight = 2, Found = 3 };
const char* action_name(Action a);

struct BodyConfig {
  double radius = 0.2;               // m
  double step = 0.25;                // m per move_forward
  double turn = 30.0 * M_PI / 180;   // rad per turn
};

// True when the disc of `radius` centred anywhere on the segment from `a` to
// `b` stays clear of the walls and the furniture.
bool segment_free(const Scene& scene, const Eigen::Vector2d& a, const Eigen::Vector2d& b, double radius);
bool position_free(const Scene& scene, const Eigen::Vector2d& p, double radius);

struct MoveResult {
  AgentPose pose;
  bool collided = false;
  double travelled = 0;  // m
};

// The pose after `action` (Found leaves it unchanged).
MoveResult apply_action(const Scene& scene, const BodyConfig& body, const AgentPose& pose, Action action);

// yaw wrapped to (-pi, pi].
double wrap_angle(double yaw);

}  // namespace daf::sim
