#pragma once
// The navigation metrics of the paper (SPL: Anderson et al., "On Evaluation of
// Embodied Navigation Agents", 2018; SNA: Chen et al., "Learning to Set Waypoints
// for Audio-Visual Navigation", 2020; docs/simulator.md):
//   SR  = 1/N sum S_i
//   SPL = 1/N sum S_i l_i / max(p_i, l_i)   (Anderson et al. 2018)
//   SNA = 1/N sum S_i n_i / max(a_i, n_i)   (Chen et al. 2020)
// with l_i the shortest path from the start to the nearest place from which
// success is possible, p_i the path walked, n_i the least number of actions
// that succeeds (found included) and a_i the actions taken. The Find Fallen
// toolkit's variant takes as l_i and n_i the agent's own path length and
// action count at the step where success first became possible for it.
#include <cstddef>
#include <vector>

namespace daf::sim {

// One episode's share: S l / max(p, l); 0 when it failed or l is not finite.
double spl_term(bool success, double shortest, double walked);
double sna_term(bool success, double least_actions, double actions);

struct EpisodeScore {
  bool success = false;
  double spl = 0, sna = 0, spl_toolkit = 0, sna_toolkit = 0;
};

struct NavigationMetrics {
  double sr = 0, spl = 0, sna = 0, spl_toolkit = 0, sna_toolkit = 0;
  std::size_t episodes = 0;
};

NavigationMetrics aggregate(const std::vector<EpisodeScore>& episodes);

}  // namespace daf::sim
