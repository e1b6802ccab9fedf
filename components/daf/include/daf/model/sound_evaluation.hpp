#pragma once
// Each method of the paper's Table II, run over dataset instances:
// the encoder alone (DAF, or the modular predictor), gradient inversion of
// the generator, and the DAF refined through the generator; plus the loss
// map's best minimum as a position estimate of its own.
#include <functional>
#include <vector>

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

// How informative the loss maps are where it matters: per instance, the
// fraction of cells whose loss is below the true position's cell (0: the
// truth is the best cell; 0.5: no better than chance). Instances whose
// truth is off the map are skipped.
std::vector<double> true_cell_percentiles(DafModel& model, const SoundDataset& data, const std::vector<std::size_t>& indices);

}  // namespace daf::model
