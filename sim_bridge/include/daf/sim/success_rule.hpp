#pragma once
// When a `found` claim succeeds (the benchmark's rule, Gan et al., CVPR 2022): the target is less
// than `distance` away (3-D, from the agent's base on the floor to the
// target's centre) and at least `min_pixels` of it are in the view's
// instance labels. The oracle answers the same question without rendering,
// for the episode's optimal references: the target counts as seen when one
// of nine points inside it (its centre and the corners of its box shrunk to
// 70 %) projects into the image and the first surface on the ray to it is
// the target's.
#include <Eigen/Core>

#include <vector>

#include "daf/sim/camera.hpp"
#include "daf/sim/rgbd_renderer.hpp"

namespace daf::sim {

struct SuccessRule {
  double distance = 2.0;  // m
  int min_pixels = 1;
};

double target_distance(const AgentPose& agent, const RenderObject& target);
bool claim_succeeds(const SuccessRule& rule, const AgentPose& agent, const RenderObject& target, const RgbdImage& view);
// The same with the target's pixels in the view already counted.
bool claim_succeeds(const SuccessRule& rule, const AgentPose& agent, const RenderObject& target, std::size_t target_pixels);

class SuccessOracle {
 public:
  SuccessOracle(const RgbdRenderer& renderer, const CameraModel& camera, const RenderObject& target, SuccessRule rule);
  // Would a claim at this pose succeed?
  bool possible_at(const AgentPose& pose) const;
  // From this place, facing one of `headings`?
  bool possible_from(const Eigen::Vector2d& place, const std::vector<double>& headings) const;
  double distance() const { return rule_.distance; }
  const RenderObject& target() const { return target_; }

 private:
  bool in_reach(const Eigen::Vector2d& place) const;
  bool sees(const CameraPose& cam) const;

  const RgbdRenderer* renderer_;
  CameraModel camera_;
  RenderObject target_;
  SuccessRule rule_;
  std::vector<Eigen::Vector3d> samples_;
};

}  // namespace daf::sim
