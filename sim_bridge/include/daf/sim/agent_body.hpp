#pragma once
// The agent's body on the floor: a disc that moves forward 0.25 m or turns
// 30 degrees per action (the benchmark's actions, Gan et al., CVPR 2022),
// and a torso that slides the camera up 0.5 m or down 0.3 m within its
// range (Find Fallen's torso actions; docs/simulator.md says how they
// differ from its controller's). A move that would take the
// disc into a wall or a piece of furniture does not happen and is reported
// as a collision. Obstacles are the room's walls and its furniture boxes;
// the small objects on the floor do not block (the real robot pushes them).
// For the collision test the disc is taken as its bounding square, so the
// free space is the room shrunk by the radius minus the furniture boxes
// grown by it: the same free space the shortest paths use (geodesic.hpp).
#include <Eigen/Core>

#include <optional>
#include <string>

#include "daf/sim/scene.hpp"
#include "daf/sim/trial.hpp"

namespace daf::sim {

// The torso actions come after found so that the first four keep the
// numbers of the four-action contract (docs/simulator-contract.md).
enum class Action { MoveForward = 0, TurnLeft = 1, TurnRight = 2, Found = 3, TorsoUp = 4, TorsoDown = 5 };
constexpr int kNumActions = 6;
const char* action_name(Action a);
// The action named `name` (move_forward, ..., torso_down), or none.
std::optional<Action> action_named(const std::string& name);

// The camera's height above the floor (m) as the torso slides: it starts at
// the camera's mount_height, moves by `up` or `down` per torso action, and a
// move that would leave [min_height, max_height] does not happen.
struct TorsoConfig {
  double min_height = 0.6;
  double max_height = 1.7;
  double up = 0.5;
  double down = 0.3;
  // Throws std::invalid_argument naming an empty range or a step that is not positive.
  void validate() const;
};

struct BodyConfig {
  double radius = 0.2;               // m
  double step = 0.25;                // m per move_forward
  double turn = 30.0 * M_PI / 180;   // rad per turn
  TorsoConfig torso;
};

// The camera height after a torso action from `height`; nullopt when it
// would pass an end of the range (the action is ignored). Any other action
// leaves the height as it is.
std::optional<double> torso_height_after(const TorsoConfig& torso, double height, Action action);

// True when the disc of `radius` centred anywhere on the segment from `a` to
// `b` stays clear of the walls and the furniture.
bool segment_free(const Scene& scene, const Eigen::Vector2d& a, const Eigen::Vector2d& b, double radius);
bool position_free(const Scene& scene, const Eigen::Vector2d& p, double radius);

struct MoveResult {
  AgentPose pose;
  bool collided = false;
  double travelled = 0;  // m
};

// The pose after `action` (found and the torso's actions leave it unchanged).
MoveResult apply_action(const Scene& scene, const BodyConfig& body, const AgentPose& pose, Action action);

// yaw wrapped to (-pi, pi].
double wrap_angle(double yaw);

}  // namespace daf::sim
