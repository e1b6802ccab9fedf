#pragma once
// How a model's acoustic belief is made (belief.hpp), fitted on the
// validation split by belief_fit.hpp and kept in the model's manifest.
#include <map>
#include <string>

#include <nlohmann/json.hpp>

namespace daf::model {

// ln b(cell) = -inverse_temperature * loss(cell) + encoder_weight * ln q(cell) + const.
struct BeliefRecipe {
  double inverse_temperature = 0;  // 1 / T of the loss map's likelihood exp(-loss / T); 0: unused
  double encoder_weight = 0;       // the weight of the encoder's own log density; 0: unused
  std::string point = "median";    // the point estimate: "median" (least expected distance) or "mode"
};

struct BeliefCalibration {
  // "posterior" (both terms), "loss_map" (the loss map alone), "encoder"
  // (the encoder's density alone); a modular predictor has only "encoder".
  std::map<std::string, BeliefRecipe> recipes;
  // An encoder without a mixture head: its density is an isotropic Gaussian
  // of this spread at its estimate (0: the model has the head).
  double gaussian_sigma_m = 0;
  nlohmann::json fit;  // what it was fitted on, and its validation figures

  bool has(const std::string& name) const { return recipes.count(name) > 0; }
  const BeliefRecipe& recipe(const std::string& name) const;  // throws ModelError naming what is missing
  nlohmann::json to_json() const;
  static BeliefCalibration from_json(const nlohmann::json& j);  // throws ModelError on a missing or bad key
};

}  // namespace daf::model
