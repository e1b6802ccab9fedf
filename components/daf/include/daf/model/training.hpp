#pragma once
// Training the DAF (or the modular predictor) on a SoundDataset: the paper's
// loss L = a CE_category + b CE_material + g MSE_position + d KL + e MSE_recon
// with the reparameterisation trick, Adam, fixed seeds, a checkpoint after
// every epoch and resume from it.
#include <cstdint>
#include <functional>
#include <map>
#include <string>

#include "daf/model/daf_model.hpp"
#include "daf/model/sound_dataset.hpp"
#include "daf/model/sound_metrics.hpp"
#include "daf/config/config.hpp"

namespace daf::model {

struct LossWeights {  // the authors' values; position_nll (the mixture head's) is ours
  double category = 0.5, material = 0.5, position = 1.0, kl = 1e-2, reconstruction = 10.0, position_nll = 0.0;
};

struct TrainConfig {
  ModelConfig model;
  LossWeights weights;
  int epochs = 30;
  int batch_size = 64;
  double learning_rate = 1e-3;
  double final_learning_rate_fraction = 0.05;  // cosine decay to this fraction
  double position_noise_m = 0.05;              // N(0, s) on position targets, as the authors
  double weight_decay = 0;                     // L2 on every weight (Adam's weight_decay)
  // Half of each batch mirrored left-right: ears swapped, correlation
  // reversed, ego y negated (exact for a symmetric head; doubles the rooms' variety).
  bool augment_mirror = false;
  std::uint64_t seed = 1;
  int threads = 0;                             // 0: every core
  std::string train_split = "train", val_split = "val";

  // Every key is checked: a mistyped one is an error naming file and key.
  static TrainConfig from(const config::Config& c);
  nlohmann::json to_json() const;
};

struct EpochReport {
  int epoch = 0, epochs = 0;
  double seconds = 0, learning_rate = 0;
  std::map<std::string, double> train_loss;  // mean over the epoch, per term
  SoundMetrics val;
  double val_reconstruction_mse = 0;
};

struct TrainCallbacks {
  std::function<void(int epoch, std::size_t batch, std::size_t batches, const std::map<std::string, double>& loss)> batch;
  std::function<void(const EpochReport&)> epoch;
  std::function<void(int next_epoch)> resumed;
  // Asked after each epoch's checkpoint: true stops the run there (as an
  // interruption would), throwing TrainingStopped; a later call resumes.
  std::function<bool(int epochs_done)> stop_after_epoch;
};

class TrainingStopped : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Trains into out_dir (checkpoint/ while training, then model.pt and
// manifest.json); resumes from out_dir/checkpoint when its config matches.
DafModel train_model(const SoundDataset& data, const TrainConfig& config, const std::string& out_dir,
                     const TrainCallbacks& callbacks = {});

// Mean reconstruction MSE of the generator on `indices` (encoder's code,
// true position): how well the field reproduces the sound.
double reconstruction_mse(DafModel& model, const SoundDataset& data, const std::vector<std::size_t>& indices);

}  // namespace daf::model
