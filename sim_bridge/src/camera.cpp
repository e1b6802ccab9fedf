#include "daf/sim/camera.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace daf::sim {

double CameraModel::fx() const { return 0.5 * width / std::tan(0.5 * horizontal_fov); }

void CameraModel::validate() const {
  auto fail = [](const std::string& what) { throw std::invalid_argument("camera: " + what); };
  if (width < 1 || height < 1 || width > 4096 || height > 4096)
    fail("width and height must be 1..4096, got " + std::to_string(width) + " x " + std::to_string(height));
  if (!(horizontal_fov > 0.01 && horizontal_fov < M_PI - 0.01)) fail("horizontal_fov must be in (0, 180) degrees");
  if (!(mount_height > 0 && mount_height < 3)) fail("mount_height must be in (0, 3) m");
  if (!(std::abs(tilt) < 0.5 * M_PI)) fail("tilt must be within +-90 degrees");
}

CameraPose camera_pose(const CameraModel& camera, const AgentPose& agent) { return camera_pose(camera, agent, camera.mount_height); }

CameraPose camera_pose(const CameraModel& camera, const AgentPose& agent, double height) {
  CameraPose p;
  p.position = {agent.x, agent.y, height};
  // Yaw about the world's z, then tilt about the body's left axis (a positive
  // angle about +y turns +x down).
  p.rotation = (Eigen::AngleAxisd(agent.yaw, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(camera.tilt, Eigen::Vector3d::UnitY()))
                   .toRotationMatrix();
  return p;
}

Eigen::Vector3d pixel_direction(const CameraModel& c, double u, double v) {
  return {1.0, (c.cx() - (u + 0.5)) / c.fx(), (c.cy() - (v + 0.5)) / c.fy()};
}

Projection project(const CameraModel& c, const CameraPose& pose, const Eigen::Vector3d& world_point) {
  const Eigen::Vector3d b = pose.rotation.transpose() * (world_point - pose.position);
  Projection p;
  p.depth = b.x();
  if (p.depth <= 0) return p;
  p.u = c.cx() - c.fx() * b.y() / b.x();  // continuous: pixel u spans [u, u + 1)
  p.v = c.cy() - c.fy() * b.z() / b.x();
  return p;
}

}  // namespace daf::sim
