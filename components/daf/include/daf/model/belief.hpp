#pragma once
// The acoustic belief (beyond the paper's loss map): a probability over the
// loss map's cells of where the object lies, summing to 1 over the map,
//   ln b(cell) = -loss(cell) / T + beta ln q(cell) + const,
// with the loss map's likelihood exp(-loss / T) and the encoder's own
// predictive density q (its mixture head, or a Gaussian at its estimate).
// Both terms read the same sound, so the weights are fitted on held-out
// rooms (belief_fit.hpp) rather than multiplied as if independent.
// No Torch here: the terms arrive as per-cell arrays.
#include <array>
#include <vector>

#include <nlohmann/json.hpp>

#include "daf/model/belief_calibration.hpp"
#include "daf/model/loss_map.hpp"

namespace daf::model {

// One sound's per-cell terms, [row * cells + col] like the loss map.
struct BeliefTerms {
  std::vector<float> loss;         // the loss map (empty without a generator)
  std::vector<float> log_density;  // ln q of the encoder, per m^2
};

struct Belief {
  LossMapGrid grid;
  AgentPose agent;
  std::vector<float> probability;  // [row * cells + col], sums to 1
  std::array<double, 2> point{};   // the recipe's point estimate, egocentric (m)
};

// Throws ModelError if the recipe needs a term the sound lacks.
Belief combine(const BeliefTerms& terms, const BeliefRecipe& recipe, const LossMapGrid& grid, const AgentPose& agent);

// The point minimising the expected distance to the truth (Weiszfeld's
// iterations), and the most probable cell's centre. Egocentric, m.
std::array<double, 2> belief_median(const LossMapGrid& grid, const std::vector<float>& probability);
std::array<double, 2> belief_mode(const LossMapGrid& grid, const std::vector<float>& probability);

// A belief fit to publish: one value per cell, finite, non-negative, summing
// to 1 within 1e-3. Throws ModelError naming what is wrong.
void check_belief(const std::vector<float>& probability, std::size_t cells);

// How a belief scores the truth.
struct TruthScore {
  bool on_map = false;
  double probability = 0;  // of the true cell
  double percentile = 0;   // fraction of cells less probable than the true one (0 off the map)
  bool in_hpd50 = false, in_hpd90 = false;  // inside the smallest region holding 50 % / 90 %
  double hpd90_area_m2 = 0;
};
TruthScore score_truth(const Belief& belief, const std::array<float, 2>& truth_ego);

struct BeliefMetrics {
  double true_cell_percentile_mean = 0;  // over every sound, off the map counting 0
  std::size_t off_map_count = 0, count = 0;
  double hpd50_coverage = 0, hpd90_coverage = 0, hpd90_area_m2_mean = 0;
  double nll_true_cell = 0;  // mean -ln b(true cell) over the sounds on the map
};
BeliefMetrics aggregate(const std::vector<TruthScore>& scores);
// Adds the metrics' keys to a method's JSON object.
void add_to_json(const BeliefMetrics& m, nlohmann::json& method);

}  // namespace daf::model
