#include "daf/sim/success_rule.hpp"

namespace daf::sim {

double target_distance(const AgentPose& a, const RenderObject& t) { return (Eigen::Vector3d(a.x, a.y, 0) - t.centre()).norm(); }

bool claim_succeeds(const SuccessRule& rule, const AgentPose& agent, const RenderObject& target, const RgbdImage& view) {
  return claim_succeeds(rule, agent, target, view.count(target.instance));
}

bool claim_succeeds(const SuccessRule& rule, const AgentPose& agent, const RenderObject& target, std::size_t target_pixels) {
  return target_distance(agent, target) < rule.distance && target_pixels >= static_cast<std::size_t>(rule.min_pixels);
}

SuccessOracle::SuccessOracle(const RgbdRenderer& renderer, const CameraModel& camera, const RenderObject& target, SuccessRule rule)
    : renderer_(&renderer), camera_(camera), target_(target), rule_(rule) {
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(target.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  samples_.push_back(target.centre());
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d corner((k & 1 ? 0.35 : -0.35) * target.extent.x(), (k & 2 ? 0.35 : -0.35) * target.extent.y(),
                                 (k & 4 ? 0.35 : -0.35) * target.extent.z());
    samples_.push_back(target.centre() + rot * corner);
  }
}

bool SuccessOracle::in_reach(const Eigen::Vector2d& p) const { return target_distance({p.x(), p.y(), 0}, target_) < rule_.distance; }

bool SuccessOracle::sees(const CameraPose& cam) const {
  for (const auto& s : samples_) {
    if (!project(camera_, cam, s).inside(camera_)) continue;
    const int hit = renderer_->first_hit(cam.position, s);
    if (hit < 0 || hit == target_.instance) return true;
  }
  return false;
}

bool SuccessOracle::possible_at(const AgentPose& pose) const {
  return in_reach({pose.x, pose.y}) && sees(camera_pose(camera_, pose));
}

bool SuccessOracle::possible_from(const Eigen::Vector2d& place, const std::vector<double>& headings) const {
  if (!in_reach(place)) return false;
  for (double yaw : headings)
    if (sees(camera_pose(camera_, {place.x(), place.y(), yaw}))) return true;
  return false;
}

}  // namespace daf::sim
