#include "daf/model/sound_evaluation.hpp"

#include <algorithm>
#include <cmath>

#include "daf/model/belief_renderer.hpp"

namespace daf::model {
namespace {

std::vector<float> psd_of(const SoundDataset& d, std::size_t i) { return d.spectra_of(i); }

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

std::map<std::string, BeliefEvaluation> belief_evaluations(DafModel& model, const SoundDataset& data,
                                                           const std::vector<std::size_t>& idx,
                                                           const std::vector<std::string>& recipes,
                                                           const EvalProgress& progress) {
  if (!model.belief) throw ModelError("the model has no belief calibration (train it again, or run dafctl calibrate)");
  const BeliefRenderer renderer(model);
  const auto inferred = infer(model, data, idx);
  std::map<std::string, BeliefEvaluation> out;
  for (std::size_t k = 0; k < idx.size(); ++k) {
    const auto terms = renderer.terms(inferred[k], psd_of(data, idx[k]), model.belief->gaussian_sigma_m);
    for (const auto& name : recipes) {
      const auto b = combine(terms, model.belief->recipe(name), renderer.grid(), {});
      SoundEstimate e = inferred[k].estimate;
      e.ego = {static_cast<float>(b.point[0]), static_cast<float>(b.point[1])};
      out[name].estimates.push_back(e);
      out[name].scores.push_back(score_truth(b, data.labels[idx[k]].ego));
    }
    tick(progress, k + 1, idx.size());
  }
  return out;
}

}  // namespace daf::model
