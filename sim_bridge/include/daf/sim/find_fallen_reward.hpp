#pragma once
// Find Fallen's reward (chuangg/find_fallen_objects,
// docker/find_fallen_challenge/tdw_gym.py `step` and controller.py
// `_cal_dis_diff`), every term a setting:
//   - step_cost is paid on every action (the benchmark: 0.01);
//   - a found claim that succeeds earns success (10);
//   - on any other action that moved the agent at least min_move (1 cm),
//     approach (1) times the sign of the change in the 3-D distance from the
//     agent's base to the target: +1 closer, -1 farther, 0 the same.
// A claim that fails, a turn and a collision earn only -step_cost. The
// benchmark's metrics (SR, SPL, SNA) do not come from the reward.
#include "daf/sim/rgbd_renderer.hpp"
#include "daf/sim/trial.hpp"

namespace daf::sim {

struct RewardConfig {
  double step_cost = 0.01;
  double success = 10.0;
  double approach = 1.0;
  double min_move = 0.01;  // m
  // Throws std::invalid_argument naming a negative or non-finite term.
  void validate() const;
};

// The reward of one action that took the agent from `before` to `after`.
double find_fallen_reward(const RewardConfig& config, const AgentPose& before, const AgentPose& after, const RenderObject& target,
                          bool claim_succeeded);

}  // namespace daf::sim
