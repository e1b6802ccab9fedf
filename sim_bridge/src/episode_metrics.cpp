#include "daf/sim/episode_metrics.hpp"

#include <algorithm>
#include <cmath>

namespace daf::sim {

double spl_term(bool success, double shortest, double walked) {
  if (!success || !std::isfinite(shortest)) return 0;
  const double denom = std::max(walked, shortest);
  return denom > 0 ? shortest / denom : 1.0;  // found from the start: a perfect episode
}

double sna_term(bool success, double least, double actions) { return spl_term(success, least, actions); }

NavigationMetrics aggregate(const std::vector<EpisodeScore>& eps) {
  NavigationMetrics m;
  m.episodes = eps.size();
  if (eps.empty()) return m;
  for (const auto& e : eps) {
    m.sr += e.success;
    m.spl += e.spl;
    m.sna += e.sna;
    m.spl_toolkit += e.spl_toolkit;
    m.sna_toolkit += e.sna_toolkit;
  }
  const double n = static_cast<double>(eps.size());
  m.sr /= n;
  m.spl /= n;
  m.sna /= n;
  m.spl_toolkit /= n;
  m.sna_toolkit /= n;
  return m;
}

}  // namespace daf::sim
