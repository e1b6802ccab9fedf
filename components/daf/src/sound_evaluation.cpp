#include "daf/model/sound_evaluation.hpp"

#include <algorithm>
#include <cmath>

namespace daf::model {
namespace {

std::vector<float> psd_of(const SoundDataset& d, std::size_t i) { return {d.psd_of(i), d.psd_of(i) + 258}; }

void tick(const EvalProgress& p, std::size_t done, std::size_t total) {
  if (p) p(done, total);
}

}  // namespace

std::vector<SoundEstimate> encoder_estimates(DafModel& model, const SoundDataset& data, const std::vector<std::size_t>& idx) {
  std::vector<SoundEstimate> out;
  for (const auto& inf : infer(model, data, idx)) out.push_back(inf.estimate);
  return out;
}

std::vector<SoundEstimate> inversion_estimates(DafModel& model, const SoundDataset& data, const std::vector<std::size_t>& idx,
                                               const InversionOptions& opt, const EvalProgress& progress) {
  std::vector<SoundEstimate> out;
  for (std::size_t k = 0; k < idx.size(); ++k) {
    out.push_back(invert_generator(model, psd_of(data, idx[k]), opt).estimate);
    tick(progress, k + 1, idx.size());
  }
  return out;
}

std::vector<SoundEstimate> refined_estimates(DafModel& model, const SoundDataset& data, const std::vector<std::size_t>& idx,
                                             const InversionOptions& opt, const EvalProgress& progress) {
  const LossMapRenderer renderer(model);
  const auto inferred = infer(model, data, idx);
  std::vector<SoundEstimate> out;
  for (std::size_t k = 0; k < idx.size(); ++k) {
    const auto psd = psd_of(data, idx[k]);
    const auto map = renderer.render(inferred[k], psd, {});
    out.push_back(refine_position(model, inferred[k], psd, map.minima, opt).estimate);
    tick(progress, k + 1, idx.size());
  }
  return out;
}

std::vector<SoundEstimate> loss_map_estimates(DafModel& model, const SoundDataset& data, const std::vector<std::size_t>& idx,
                                              const EvalProgress& progress) {
  const LossMapRenderer renderer(model);
  const auto inferred = infer(model, data, idx);
  std::vector<SoundEstimate> out;
  for (std::size_t k = 0; k < idx.size(); ++k) {
    const auto map = renderer.render(inferred[k], psd_of(data, idx[k]), {});
    SoundEstimate e = inferred[k].estimate;
    if (!map.minima.empty()) e.ego = {static_cast<float>(map.minima[0].ego[0]), static_cast<float>(map.minima[0].ego[1])};
    out.push_back(e);
    tick(progress, k + 1, idx.size());
  }
  return out;
}

std::vector<double> true_cell_percentiles(DafModel& model, const SoundDataset& data, const std::vector<std::size_t>& idx) {
  const LossMapRenderer renderer(model);
  const auto inferred = infer(model, data, idx);
  std::vector<double> out;
  for (std::size_t k = 0; k < idx.size(); ++k) {
    const auto& g = renderer.grid();
    const auto& truth = data.labels[idx[k]].ego;
    const double half = g.cells * g.resolution / 2;
    const int col = static_cast<int>(std::floor((truth[0] + half) / g.resolution));
    const int row = static_cast<int>(std::floor((truth[1] + half) / g.resolution));
    if (col < 0 || row < 0 || col >= g.cells || row >= g.cells) continue;
    const auto map = renderer.render(inferred[k], psd_of(data, idx[k]), {});
    const float at_truth = map.values[static_cast<std::size_t>(row * g.cells + col)];
    const auto below = std::count_if(map.values.begin(), map.values.end(), [&](float v) { return v < at_truth; });
    out.push_back(static_cast<double>(below) / static_cast<double>(map.values.size()));
  }
  return out;
}

}  // namespace daf::model
