#pragma once
// Running the encoder: one sound, or dataset instances in batches.
#include <vector>

#include "daf/model/daf_model.hpp"
#include "daf/model/sound_dataset.hpp"
#include "daf/model/sound_metrics.hpp"

namespace daf::model {

// The encoder's reading of one sound.
struct Inference {
  SoundEstimate estimate;          // position, category and material logits
  std::vector<float> mu, logvar;   // the latent's posterior
  std::vector<float> mixture;      // K x kMixtureParams raw (position_mixture.hpp); empty without the head
};

// Tensors of dataset instances (copies, in the order of `indices`).
struct InputBatch {
  torch::Tensor spec, xcorr, psd;  // B x 2 x bands x frames, B x lags, B x spectra_size (raw)
};
InputBatch gather_inputs(const SoundDataset& data, const std::vector<std::size_t>& indices);
InputBatch to_batch(const SoundInput& input, const InputSpec& spec);

std::vector<Inference> infer(DafModel& model, const InputBatch& batch);
Inference infer(DafModel& model, const SoundInput& input);
// All of `indices`, `batch_size` at a time.
std::vector<Inference> infer(DafModel& model, const SoundDataset& data, const std::vector<std::size_t>& indices,
                             std::size_t batch_size = 64);

}  // namespace daf::model
