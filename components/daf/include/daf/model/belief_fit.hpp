#pragma once
// Fitting a model's belief calibration (belief_calibration.hpp) by maximum
// likelihood of the true cell: the mean ln b(true cell) over sounds whose
// truth lies on the map. With s = -a loss + beta ln q, ln b(true) =
// s(true) - logsumexp(s) is concave in (a, beta), so golden-section
// searches, alternated, find the maximum. Fit on the validation split:
// the test rooms are for reporting.
#include <utility>
#include <vector>

#include "daf/model/belief.hpp"
#include "daf/model/belief_calibration.hpp"
#include "daf/model/daf_model.hpp"
#include "daf/model/sound_dataset.hpp"

namespace daf::model {

struct BeliefFitOptions {
  std::size_t max_sounds = 800;  // the first of `indices`: enough for 2 parameters
};

// The weights (a = 1 / T, beta) maximising the mean ln b(true cell) over
// sounds: terms[k] and the cell of its truth truths[k] (-1: off the map,
// not counted). Only the weights asked for are free (the others stay 0);
// a is searched in [0, a_max], beta in [0, 3].
std::pair<double, double> fit_weights(const std::vector<BeliefTerms>& terms, const std::vector<int>& truths, bool fit_loss,
                                      bool fit_density, double a_max);
// Their mean ln b(true cell).
double mean_log_likelihood(const std::vector<BeliefTerms>& terms, const std::vector<int>& truths, double a, double beta);

// Recipes "encoder" always, "loss_map" and "posterior" with a generator;
// each recipe's point ("median" or "mode") is the one with the smaller mean
// error on the same sounds.
BeliefCalibration fit_belief(DafModel& model, const SoundDataset& data, const std::vector<std::size_t>& indices,
                             const BeliefFitOptions& options = {});

}  // namespace daf::model
