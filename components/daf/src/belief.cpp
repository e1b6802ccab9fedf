#include "daf/model/belief.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace daf::model {

Belief combine(const BeliefTerms& t, const BeliefRecipe& r, const LossMapGrid& grid, const AgentPose& agent) {
  const std::size_t n = static_cast<std::size_t>(grid.cells) * static_cast<std::size_t>(grid.cells);
  const bool use_loss = r.inverse_temperature > 0, use_density = r.encoder_weight > 0;
  if (use_loss && t.loss.size() != n) throw ModelError("belief: the recipe needs a loss map of " + std::to_string(n) + " cells");
  if (use_density && t.log_density.size() != n)
    throw ModelError("belief: the recipe needs the encoder's density on " + std::to_string(n) + " cells");
  std::vector<double> s(n, 0.0);
  double top = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    if (use_loss) s[i] -= r.inverse_temperature * t.loss[i];
    if (use_density) s[i] += r.encoder_weight * t.log_density[i];
    top = std::max(top, s[i]);
  }
  double sum = 0;
  for (auto& v : s) sum += (v = std::exp(v - top));
  Belief b{grid, agent, std::vector<float>(n), {}};
  for (std::size_t i = 0; i < n; ++i) b.probability[i] = static_cast<float>(s[i] / sum);
  b.point = r.point == "mode" ? belief_mode(grid, b.probability) : belief_median(grid, b.probability);
  return b;
}

std::array<double, 2> belief_mode(const LossMapGrid& g, const std::vector<float>& p) {
  const auto best = static_cast<int>(std::max_element(p.begin(), p.end()) - p.begin());
  return g.cell_centre(best % g.cells, best / g.cells);
}

std::array<double, 2> belief_median(const LossMapGrid& g, const std::vector<float>& p) {
  // The cells that matter (all but a negligible tail), and their mean as the start.
  const float top = *std::max_element(p.begin(), p.end());
  std::vector<std::array<double, 3>> cells;  // x, y, weight
  double x = 0, y = 0, total = 0;
  for (int i = 0; i < static_cast<int>(p.size()); ++i) {
    if (p[static_cast<std::size_t>(i)] < 1e-6f * top) continue;
    const auto c = g.cell_centre(i % g.cells, i / g.cells);
    const double w = p[static_cast<std::size_t>(i)];
    cells.push_back({c[0], c[1], w});
    x += w * c[0], y += w * c[1], total += w;
  }
  x /= total, y /= total;
  // Weiszfeld: each step the distance-weighted mean; the floor keeps a
  // cell at the current point from dominating (a tenth of a cell).
  const double floor = g.resolution / 10;
  for (int it = 0; it < 100; ++it) {
    double nx = 0, ny = 0, nw = 0;
    for (const auto& c : cells) {
      const double w = c[2] / std::max(floor, std::hypot(c[0] - x, c[1] - y));
      nx += w * c[0], ny += w * c[1], nw += w;
    }
    nx /= nw, ny /= nw;
    const double step = std::hypot(nx - x, ny - y);
    x = nx, y = ny;
    if (step < 1e-4) break;
  }
  return {x, y};
}

void check_belief(const std::vector<float>& p, std::size_t cells) {
  if (p.size() != cells)
    throw ModelError("belief has " + std::to_string(p.size()) + " values for " + std::to_string(cells) + " cells");
  double sum = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!std::isfinite(p[i]) || p[i] < 0)
      throw ModelError("belief value " + std::to_string(i) + " is " + std::to_string(p[i]) + " (must be finite, >= 0)");
    sum += p[i];
  }
  if (std::abs(sum - 1) > 1e-3) throw ModelError("belief sums to " + std::to_string(sum) + ", not 1");
}

TruthScore score_truth(const Belief& b, const std::array<float, 2>& truth) {
  TruthScore s;
  const int cell = b.grid.cell_index({truth[0], truth[1]});
  // The smallest region holding a mass: the most probable cells first.
  std::vector<float> sorted = b.probability;
  std::sort(sorted.begin(), sorted.end(), std::greater<float>());
  auto region = [&](double mass) {  // cells needed, and the probability of the last one in
    double acc = 0;
    std::size_t k = 0;
    while (k < sorted.size() && acc < mass) acc += sorted[k++];
    return std::pair{k, sorted[k - 1]};
  };
  const auto [n90, edge90] = region(0.9);
  const auto edge50 = region(0.5).second;
  s.hpd90_area_m2 = static_cast<double>(n90) * b.grid.resolution * b.grid.resolution;
  if (cell < 0) return s;
  s.on_map = true;
  s.probability = b.probability[static_cast<std::size_t>(cell)];
  const auto below = std::count_if(b.probability.begin(), b.probability.end(), [&](float v) { return v < s.probability; });
  s.percentile = static_cast<double>(below) / static_cast<double>(b.probability.size());
  s.in_hpd50 = s.probability >= edge50;
  s.in_hpd90 = s.probability >= edge90;
  return s;
}

BeliefMetrics aggregate(const std::vector<TruthScore>& scores) {
  BeliefMetrics m;
  m.count = scores.size();
  if (scores.empty()) return m;
  std::size_t on = 0;
  for (const auto& s : scores) {
    m.true_cell_percentile_mean += s.percentile;
    m.hpd50_coverage += s.in_hpd50;
    m.hpd90_coverage += s.in_hpd90;
    m.hpd90_area_m2_mean += s.hpd90_area_m2;
    if (!s.on_map) {
      ++m.off_map_count;
      continue;
    }
    ++on;
    m.nll_true_cell -= std::log(std::max(s.probability, 1e-30));
  }
  const auto n = static_cast<double>(scores.size());
  m.true_cell_percentile_mean /= n;
  m.hpd50_coverage /= n;
  m.hpd90_coverage /= n;
  m.hpd90_area_m2_mean /= n;
  if (on) m.nll_true_cell /= static_cast<double>(on);
  return m;
}

void add_to_json(const BeliefMetrics& m, nlohmann::json& j) {
  j["true_cell_percentile_mean"] = m.true_cell_percentile_mean;
  j["off_map_count"] = m.off_map_count;
  j["hpd50_coverage"] = m.hpd50_coverage;
  j["hpd90_coverage"] = m.hpd90_coverage;
  j["hpd90_area_m2_mean"] = m.hpd90_area_m2_mean;
  j["nll_true_cell"] = m.nll_true_cell;
  j["belief_count"] = m.count;
}

}  // namespace daf::model
