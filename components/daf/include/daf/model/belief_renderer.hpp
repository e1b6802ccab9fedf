#pragma once
// A model's acoustic belief for one sound (belief.hpp): its loss map, if it
// has a generator, and its encoder's density over the same grid, combined
// by a recipe of the model's calibration.
#include <memory>
#include <string>
#include <vector>

#include "daf/model/belief.hpp"
#include "daf/model/daf_model.hpp"
#include "daf/model/inference.hpp"
#include "daf/model/loss_map.hpp"

namespace daf::model {

class BeliefRenderer {
 public:
  explicit BeliefRenderer(DafModel& model, const LossMapGrid& grid = {});
  // The per-cell terms. `gaussian_sigma_m` stands in for an encoder without
  // a mixture head; `map`, if given, receives the loss map with its minima.
  BeliefTerms terms(const Inference& inference, const std::vector<float>& spectra, double gaussian_sigma_m,
                    LossMap* map = nullptr) const;
  // With the model's calibration; throws ModelError if it has none or lacks the recipe.
  Belief render(const Inference& inference, const std::vector<float>& spectra, const AgentPose& agent,
                const std::string& recipe = "posterior", LossMap* map = nullptr) const;
  const LossMapGrid& grid() const { return grid_; }
  bool has_loss_map() const { return loss_maps_ != nullptr; }

 private:
  DafModel& model_;
  LossMapGrid grid_;
  std::unique_ptr<LossMapRenderer> loss_maps_;
  torch::Tensor cells_;  // 1 x cells^2 x 2, egocentric centres
};

// The recipe a model publishes: "posterior" when its generator renders a loss
// map (a PSD target), else "encoder".
std::string published_recipe(const DafModel& model);

}  // namespace daf::model
