#include "daf/model/belief_fit.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

#include "daf/model/belief_renderer.hpp"
#include "daf/model/inference.hpp"

namespace daf::model {
namespace {

constexpr double kMaxWeight = 3;

// The maximum of a concave function on [lo, hi].
double golden_max(const std::function<double(double)>& f, double lo, double hi) {
  const double g = (std::sqrt(5.0) - 1) / 2;
  double a = lo, b = hi, c = b - g * (b - a), d = a + g * (b - a), fc = f(c), fd = f(d);
  for (int it = 0; it < 40; ++it) {
    if (fc >= fd) {
      b = d, d = c, fd = fc, c = b - g * (b - a), fc = f(c);
    } else {
      a = c, c = d, fc = fd, d = a + g * (b - a), fd = f(d);
    }
  }
  return (a + b) / 2;
}

// Mean distance to the truth of a recipe's median and mode.
std::pair<double, double> point_errors(const std::vector<BeliefTerms>& terms, const std::vector<std::array<float, 2>>& truth,
                                       BeliefRecipe r, const LossMapGrid& grid) {
  double median = 0, mode = 0;
  r.point = "median";
  for (std::size_t k = 0; k < terms.size(); ++k) {
    const auto b = combine(terms[k], r, grid, {});
    const auto m = belief_mode(grid, b.probability);
    median += std::hypot(b.point[0] - truth[k][0], b.point[1] - truth[k][1]);
    mode += std::hypot(m[0] - truth[k][0], m[1] - truth[k][1]);
  }
  const auto n = static_cast<double>(std::max<std::size_t>(1, terms.size()));
  return {median / n, mode / n};
}

}  // namespace

double mean_log_likelihood(const std::vector<BeliefTerms>& terms, const std::vector<int>& truths, double a, double beta) {
  double total = 0;
  std::size_t n = 0;
  std::vector<double> s;
  for (std::size_t k = 0; k < terms.size(); ++k) {
    if (truths[k] < 0) continue;
    const auto& t = terms[k];
    s.assign(std::max(t.loss.size(), t.log_density.size()), 0.0);
    if (a > 0)
      for (std::size_t i = 0; i < s.size(); ++i) s[i] -= a * t.loss[i];
    if (beta > 0)
      for (std::size_t i = 0; i < s.size(); ++i) s[i] += beta * t.log_density[i];
    const double top = *std::max_element(s.begin(), s.end());
    double sum = 0;
    for (const double v : s) sum += std::exp(v - top);
    total += s[static_cast<std::size_t>(truths[k])] - top - std::log(sum);
    ++n;
  }
  return n ? total / static_cast<double>(n) : 0;
}

std::pair<double, double> fit_weights(const std::vector<BeliefTerms>& terms, const std::vector<int>& truths, bool fit_loss,
                                      bool fit_density, double a_max) {
  auto ll = [&](double a, double b) { return mean_log_likelihood(terms, truths, a, b); };
  if (fit_loss && !fit_density) return {golden_max([&](double a) { return ll(a, 0); }, 0, a_max), 0.0};
  if (!fit_loss) return {0.0, golden_max([&](double b) { return ll(0, b); }, 0, kMaxWeight)};
  // Both: alternate, from the loss map alone (concave: the alternation climbs to the joint maximum).
  double a = golden_max([&](double x) { return ll(x, 0); }, 0, a_max), b = 0;
  for (int round = 0; round < 4; ++round) {
    b = golden_max([&](double y) { return ll(a, y); }, 0, kMaxWeight);
    a = golden_max([&](double x) { return ll(x, b); }, 0, a_max);
  }
  return {a, b};
}

BeliefCalibration fit_belief(DafModel& model, const SoundDataset& data, const std::vector<std::size_t>& indices,
                             const BeliefFitOptions& opt) {
  std::vector<std::size_t> idx(indices.begin(), indices.begin() + static_cast<long>(std::min(indices.size(), opt.max_sounds)));
  if (idx.empty()) throw ModelError("fit_belief: no sounds to fit on");
  const auto inferred = infer(model, data, idx);
  BeliefCalibration cal;
  if (model.config.position_mixture == 0) {  // an isotropic Gaussian: sigma^2 = E|error|^2 / 2 maximises its likelihood
    double sq = 0;
    for (std::size_t k = 0; k < idx.size(); ++k) {
      const auto& e = inferred[k].estimate.ego;
      const auto& t = data.labels[idx[k]].ego;
      sq += (e[0] - t[0]) * (e[0] - t[0]) + (e[1] - t[1]) * (e[1] - t[1]);
    }
    cal.gaussian_sigma_m = std::sqrt(sq / (2.0 * static_cast<double>(idx.size())));
  }
  const BeliefRenderer renderer(model);
  const auto& grid = renderer.grid();
  std::vector<BeliefTerms> terms(idx.size());
  std::vector<int> truths(idx.size());
  std::vector<std::array<float, 2>> truth_ego(idx.size());
  std::size_t on_map = 0;
  double loss_range = 0;
  for (std::size_t k = 0; k < idx.size(); ++k) {
    terms[k] = renderer.terms(inferred[k], data.spectra_of(idx[k]), cal.gaussian_sigma_m);
    truth_ego[k] = data.labels[idx[k]].ego;
    truths[k] = grid.cell_index({truth_ego[k][0], truth_ego[k][1]});
    on_map += truths[k] >= 0;
    if (!terms[k].loss.empty()) {
      const auto [lo, hi] = std::minmax_element(terms[k].loss.begin(), terms[k].loss.end());
      loss_range += (*hi - *lo) / static_cast<double>(idx.size());
    }
  }
  if (on_map == 0) throw ModelError("fit_belief: no sound's truth lies on the map");
  nlohmann::json lls;
  auto add = [&](const std::string& name, std::pair<double, double> w) {
    cal.recipes[name] = {w.first, w.second, "median"};
    lls[name] = mean_log_likelihood(terms, truths, w.first, w.second);
  };
  add("encoder", fit_weights(terms, truths, false, true, 0));
  if (renderer.has_loss_map()) {
    // 1 / T up to 100 per unit of a map's loss range: far sharper than any fit.
    const double a_max = 100 / std::max(1e-9, loss_range);
    add("loss_map", fit_weights(terms, truths, true, false, a_max));
    add("posterior", fit_weights(terms, truths, true, true, a_max));
  }
  nlohmann::json errors;
  for (auto& [name, r] : cal.recipes) {
    const auto [median, mode] = point_errors(terms, truth_ego, r, grid);
    r.point = mode < median ? "mode" : "median";
    errors[name] = {{"median", median}, {"mode", mode}};
  }
  cal.fit = {{"split", data.labels[idx.front()].split}, {"sounds", idx.size()}, {"on_map", on_map},
             {"mean_log_likelihood_true_cell", lls}, {"point_error_mean_m", errors}};
  return cal;
}

}  // namespace daf::model
