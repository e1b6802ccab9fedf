#pragma once
// Each method of the paper's Table II, run over dataset instances:
// the encoder alone (DAF, or the modular predictor), gradient inversion of
// the generator, and the DAF refined through the generator; plus the loss
// map's best minimum as a position estimate of its own, and the beliefs.
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "daf/model/belief.hpp"
#include "daf/model/inversion.hpp"
#include "daf/model/loss_map.hpp"
#include "daf/model/sound_metrics.hpp"

namespace daf::model {

using EvalProgress = std::function<void(std::size_t done, std::size_t total)>;

std::vector<SoundEstimate> encoder_estimates(DafModel& model, const SoundDataset& data, const std::vector<std::size_t>& indices);

std::vector<SoundEstimate> inversion_estimates(DafModel& model, const SoundDataset& data,
                                               const std::vector<std::size_t>& indices, const InversionOptions& options = {},
                                               const EvalProgress& progress = {});

// The encoder's estimates with positions refined from it and the loss map's minima.
std::vector<SoundEstimate> refined_estimates(DafModel& model, const SoundDataset& data,
                                             const std::vector<std::size_t>& indices, const InversionOptions& options = {},
                                             const EvalProgress& progress = {});

// The encoder's classes with the loss map's best minimum as the position.
std::vector<SoundEstimate> loss_map_estimates(DafModel& model, const SoundDataset& data,
                                              const std::vector<std::size_t>& indices, const EvalProgress& progress = {});

// Each sound's belief by each of `recipes` of the model's calibration
// (belief.hpp): its point estimate, with the encoder's classes, and how it
// scores the truth. Over every sound: a truth off the map scores 0.
struct BeliefEvaluation {
  std::vector<SoundEstimate> estimates;
  std::vector<TruthScore> scores;
};
std::map<std::string, BeliefEvaluation> belief_evaluations(DafModel& model, const SoundDataset& data,
                                                           const std::vector<std::size_t>& indices,
                                                           const std::vector<std::string>& recipes,
                                                           const EvalProgress& progress = {});

}  // namespace daf::model
