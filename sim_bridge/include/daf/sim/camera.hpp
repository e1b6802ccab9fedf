#pragma once
// The agent's head camera: a pinhole with square pixels, mounted at a height
// and tilted down, looking along the agent's heading.
//
// Camera body frame: x forward (the optical axis), y left, z up, like the
// agent's egocentric frame. Pixel (u, v) (column, row, row 0 on top) has its
// centre at (u + 0.5, v + 0.5) and sees along the body direction
//   d = (1, (cx - (u + 0.5)) / fx, (cy - (v + 0.5)) / fy),
// whose forward component is 1: a point at t * d has depth t.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "daf/sim/trial.hpp"

namespace daf::sim {

struct CameraModel {
  int width = 300, height = 300;  // the benchmark's camera
  double horizontal_fov = 90.0 * M_PI / 180.0;  // rad
  double mount_height = 1.2;                    // m above the floor
  double tilt = 30.0 * M_PI / 180.0;            // rad below the horizon
  // Surfaces' procedural patterns (rgbd_renderer.hpp) drawn, or each surface
  // in its base colour alone: a cheaper view for training learning agents
  // (a 300-pixel step 1.6 x faster, docs/performance.md), not the
  // benchmark's look. Depth and labels are the same either way.
  bool textured = true;

  double fx() const;
  double fy() const { return fx(); }  // square pixels
  double cx() const { return 0.5 * width; }
  double cy() const { return 0.5 * height; }
  // Throws std::invalid_argument naming the field when out of range.
  void validate() const;
};

// Where the camera is and how it is turned: columns of `rotation` are the
// body's forward, left and up axes in the world.
struct CameraPose {
  Eigen::Vector3d position{0, 0, 0};
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Quaterniond quaternion() const { return Eigen::Quaterniond(rotation).normalized(); }
};

CameraPose camera_pose(const CameraModel& camera, const AgentPose& agent);
// With the camera `height` m above the floor instead of its mount_height
// (the torso moved it: agent_body.hpp).
CameraPose camera_pose(const CameraModel& camera, const AgentPose& agent, double height);

// Body direction of pixel (u, v) (forward component 1).
Eigen::Vector3d pixel_direction(const CameraModel& camera, double u, double v);

// Continuous pixel coordinates (u, v) and depth of a world point; depth <= 0
// when the point is behind the camera.
struct Projection {
  double u = 0, v = 0, depth = 0;
  bool inside(const CameraModel& c) const { return depth > 0 && u >= 0 && v >= 0 && u < c.width && v < c.height; }
};
Projection project(const CameraModel& camera, const CameraPose& pose, const Eigen::Vector3d& world_point);

}  // namespace daf::sim
