#include "daf/model/belief_calibration.hpp"

#include <cmath>

#include "daf/model/model_file.hpp"

namespace daf::model {

const BeliefRecipe& BeliefCalibration::recipe(const std::string& name) const {
  const auto it = recipes.find(name);
  if (it == recipes.end()) throw ModelError("the belief calibration has no '" + name + "' recipe");
  return it->second;
}

nlohmann::json BeliefCalibration::to_json() const {
  nlohmann::json r = nlohmann::json::object();
  for (const auto& [name, b] : recipes)
    r[name] = {{"inverse_temperature", b.inverse_temperature}, {"encoder_weight", b.encoder_weight}, {"point", b.point}};
  return {{"recipes", r}, {"gaussian_sigma_m", gaussian_sigma_m}, {"fit", fit}};
}

BeliefCalibration BeliefCalibration::from_json(const nlohmann::json& j) {
  try {
    BeliefCalibration c;
    for (const auto& [name, b] : j.at("recipes").items()) {
      BeliefRecipe r{b.at("inverse_temperature").get<double>(), b.at("encoder_weight").get<double>(),
                     b.at("point").get<std::string>()};
      if (!std::isfinite(r.inverse_temperature) || r.inverse_temperature < 0 || !std::isfinite(r.encoder_weight) ||
          r.encoder_weight < 0)
        throw ModelError("recipe '" + name + "': weights must be finite and non-negative");
      if (r.inverse_temperature == 0 && r.encoder_weight == 0)
        throw ModelError("recipe '" + name + "' uses neither the loss map nor the encoder");
      if (r.point != "median" && r.point != "mode") throw ModelError("recipe '" + name + "': point must be median or mode");
      c.recipes[name] = r;
    }
    c.gaussian_sigma_m = j.at("gaussian_sigma_m").get<double>();
    if (!(c.gaussian_sigma_m >= 0)) throw ModelError("gaussian_sigma_m must be non-negative");
    c.fit = j.value("fit", nlohmann::json::object());
    return c;
  } catch (const nlohmann::json::exception& e) {
    throw ModelError(std::string("belief: ") + e.what());
  }
}

}  // namespace daf::model
