#include "daf/model/sound_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace daf::model {

std::vector<int> top_k(const float* scores, int n, int k) {
  std::vector<int> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  k = std::min(k, n);
  std::partial_sort(order.begin(), order.begin() + k, order.end(), [scores](int a, int b) { return scores[a] > scores[b]; });
  order.resize(static_cast<std::size_t>(k));
  return order;
}

std::vector<float> softmax(const float* logits, int n) {
  if (n <= 0) return {};
  std::vector<float> p(logits, logits + n);
  float mx = p[0];
  for (float v : p) mx = std::max(mx, v);
  double sum = 0;
  for (auto& v : p) sum += (v = std::exp(v - mx));
  for (auto& v : p) v = static_cast<float>(v / sum);
  return p;
}

SoundMetrics score(const std::vector<SoundEstimate>& est, const SoundDataset& data, const std::vector<std::size_t>& idx) {
  if (est.size() != idx.size()) throw std::invalid_argument("score: one estimate per instance");
  SoundMetrics m;
  m.count = idx.size();
  if (idx.empty()) return m;
  std::vector<double> err;
  for (std::size_t k = 0; k < idx.size(); ++k) {
    const auto& l = data.labels[idx[k]];
    const auto& e = est[k];
    err.push_back(std::hypot(e.ego[0] - l.ego[0], e.ego[1] - l.ego[1]));
    const auto cat = top_k(e.category.data(), kNumCategories, 3);
    m.category_top1 += cat[0] == l.category;
    m.category_top3 += std::find(cat.begin(), cat.end(), l.category) != cat.end();
    m.material_top1 += top_k(e.material.data(), 10, 1)[0] == l.material;
  }
  const double n = static_cast<double>(idx.size());
  m.position_error_mean_m = std::accumulate(err.begin(), err.end(), 0.0) / n;
  std::sort(err.begin(), err.end());
  const std::size_t h = err.size() / 2;
  m.position_error_median_m = err.size() % 2 ? err[h] : 0.5 * (err[h - 1] + err[h]);
  m.category_top1 /= n;
  m.category_top3 /= n;
  m.material_top1 /= n;
  return m;
}

nlohmann::json to_json(const SoundMetrics& m) {
  return {{"position_error_mean_m", m.position_error_mean_m}, {"position_error_median_m", m.position_error_median_m},
          {"category_top1", m.category_top1}, {"category_top3", m.category_top3},
          {"material_top1", m.material_top1}, {"count", m.count}};
}

}  // namespace daf::model
