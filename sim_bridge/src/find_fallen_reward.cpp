#include "daf/sim/find_fallen_reward.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "daf/sim/success_rule.hpp"

namespace daf::sim {

void RewardConfig::validate() const {
  auto check = [](const char* name, double v) {
    if (!std::isfinite(v) || v < 0) throw std::invalid_argument(std::string("reward.") + name + " must be finite and >= 0, got " + std::to_string(v));
  };
  check("step_cost", step_cost);
  check("success", success);
  check("approach", approach);
  check("min_move", min_move);
}

double find_fallen_reward(const RewardConfig& c, const AgentPose& before, const AgentPose& after, const RenderObject& target,
                          bool claim_succeeded) {
  double r = -c.step_cost;
  if (claim_succeeded) return r + c.success;
  if (std::hypot(after.x - before.x, after.y - before.y) < c.min_move) return r;
  const double closer = target_distance(before, target) - target_distance(after, target);
  return r + c.approach * (closer > 0 ? 1.0 : closer < 0 ? -1.0 : 0.0);
}

}  // namespace daf::sim
