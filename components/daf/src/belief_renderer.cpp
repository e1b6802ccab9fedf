#include "daf/model/belief_renderer.hpp"

#include <cmath>

namespace daf::model {

BeliefRenderer::BeliefRenderer(DafModel& model, const LossMapGrid& grid) : model_(model), grid_(grid) {
  if (model.generator && model.config.psd_target()) loss_maps_ = std::make_unique<LossMapRenderer>(model, grid);
  cells_ = torch::tensor(grid.cell_centres()).view({1, -1, 2});
}

BeliefTerms BeliefRenderer::terms(const Inference& inf, const std::vector<float>& spectra, double sigma, LossMap* map) const {
  BeliefTerms t;
  if (loss_maps_) {
    auto m = loss_maps_->render(inf, spectra, map ? map->agent : AgentPose{});
    t.loss = m.values;
    if (map) *map = std::move(m);
  }
  const std::size_t n = static_cast<std::size_t>(cells_.size(1));
  if (!inf.mixture.empty()) {
    torch::NoGradGuard no_grad;
    const auto raw = torch::tensor(inf.mixture).view({1, -1, kMixtureParams});
    const auto ld = mixture_log_density(raw, cells_).view({-1}).contiguous();
    t.log_density.assign(ld.data_ptr<float>(), ld.data_ptr<float>() + n);
  } else if (sigma > 0) {
    t.log_density.resize(n);
    const float* c = cells_.data_ptr<float>();
    const double ex = inf.estimate.ego[0], ey = inf.estimate.ego[1], norm = -std::log(2 * M_PI * sigma * sigma);
    for (std::size_t i = 0; i < n; ++i) {
      const double dx = c[2 * i] - ex, dy = c[2 * i + 1] - ey;
      t.log_density[i] = static_cast<float>(norm - (dx * dx + dy * dy) / (2 * sigma * sigma));
    }
  }
  return t;
}

Belief BeliefRenderer::render(const Inference& inf, const std::vector<float>& spectra, const AgentPose& agent,
                              const std::string& recipe, LossMap* map) const {
  if (!model_.belief) throw ModelError("the model's manifest has no belief calibration (train it again, or run dafctl calibrate)");
  const auto& cal = *model_.belief;
  if (map) map->agent = agent;
  return combine(terms(inf, spectra, cal.gaussian_sigma_m, map), cal.recipe(recipe), grid_, agent);
}

// A posterior needs a loss map, and only a generator of a PSD renders one: an
// STFT-target model's belief is its encoder's (belief_fit fits no other).
std::string published_recipe(const DafModel& model) {
  return model.generator && model.config.psd_target() ? "posterior" : "encoder";
}

}  // namespace daf::model
