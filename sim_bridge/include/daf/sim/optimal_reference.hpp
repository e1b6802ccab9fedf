#pragma once
// The references of SPL and SNA for an episode (episode_metrics.hpp),
// computed on the true map:
//   shortest_path: the geodesic (geodesic.hpp) from the start to the nearest
//     place from which a claim can succeed facing one of the agent's headings,
//     over places on a grid of `cell` m within reach of the target;
//   least_actions: a breadth-first search over the agent's own moves
//     (0.25 m forward, 30 degree turns, collisions included) to the first pose
//     at which a claim succeeds, plus the claim itself. Poses that fall in the
//     same `cell` x heading bin are merged (the first one found stands for
//     the bin), which keeps the search small; it can overestimate by a move
//     where two poses of one bin differ in what they reach.
// Both use the success oracle (success_rule.hpp). Unreachable: +inf and -1.
#include <limits>

#include "daf/sim/agent_body.hpp"
#include "daf/sim/success_rule.hpp"

namespace daf::sim {

struct OptimalReference {
  double shortest_path = std::numeric_limits<double>::infinity();
  int least_actions = -1;
};

// The agent's reachable headings from a start yaw: yaw + k * turn.
std::vector<double> headings_from(double yaw, const BodyConfig& body);

double shortest_path_to_success(const Scene& scene, const BodyConfig& body, const SuccessOracle& oracle,
                                const AgentPose& start, double cell = 0.05);
int least_actions_to_success(const Scene& scene, const BodyConfig& body, const SuccessOracle& oracle,
                             const AgentPose& start, int max_actions, double cell = 0.05);
OptimalReference optimal_reference(const Scene& scene, const BodyConfig& body, const SuccessOracle& oracle,
                                   const AgentPose& start, int max_actions);

}  // namespace daf::sim
