#pragma once
// A resumable training run: OUT/checkpoint holds the weights (the model
// saves them into dir()), the optimizer and state.json, written last so
// that it vouches for the two beside it. A run is named by its run key (its
// config and data): a finished model or a checkpoint of another key is never
// taken for this run's. Both trainings (the DAF's, the segmenter's) use it.
#include <torch/serialize.h>

#include <nlohmann/json.hpp>
#include <string>

namespace daf::model {

class Checkpoint {
 public:
  Checkpoint(const std::string& out_dir, nlohmann::json run_key);

  // Whether OUT holds the finished model of this run (its manifest's run key).
  bool finished() const;
  // Reads OUT/checkpoint/state.json, if there is one; ModelError when it is
  // another run's.
  void open();
  // Whether a checkpoint of this run is there to go on from.
  bool resuming() const { return !state_.is_null(); }
  const std::string& dir() const { return dir_; }
  const nlohmann::json& run_key() const { return key_; }

  // Restores the optimizer of a resumed run; returns the epochs done (0 for a new run).
  template <class Optimizer>
  int restore(Optimizer& optimizer) {
    if (!resuming()) return 0;
    torch::load(optimizer, dir_ + "/optimizer.pt");
    return epochs_done_;
  }
  // After an epoch whose weights the model saved in dir(): the optimizer,
  // then the state with the epoch's record appended to the history.
  template <class Optimizer>
  void commit(Optimizer& optimizer, int epochs_done, double epoch_seconds, nlohmann::json record) {
    torch::save(optimizer, dir_ + "/optimizer.pt");
    write_state(epochs_done, epoch_seconds, std::move(record));
  }
  // The training seconds and epoch records so far, this session's included.
  double seconds() const { return seconds_; }
  const nlohmann::json& history() const { return history_; }
  // Once the finished model is saved beside it.
  void remove() const;

 private:
  void write_state(int epochs_done, double epoch_seconds, nlohmann::json record);

  std::string out_, dir_;
  nlohmann::json key_, state_;
  int epochs_done_ = 0;
  double seconds_ = 0;
  nlohmann::json history_ = nlohmann::json::array();
};

// The cosine schedule both trainings use: from `base` at epoch 0 down to
// base * final_fraction at the last, set on every group of the optimizer.
// Returns the rate set.
double cosine_learning_rate(double base, double final_fraction, int epoch, int epochs);
template <class Optimizer, class Options>
double set_cosine_learning_rate(Optimizer& optimizer, double base, double final_fraction, int epoch, int epochs) {
  const double lr = cosine_learning_rate(base, final_fraction, epoch, epochs);
  for (auto& group : optimizer.param_groups()) static_cast<Options&>(group.options()).lr(lr);
  return lr;
}

}  // namespace daf::model
