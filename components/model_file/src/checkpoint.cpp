#include "daf/model/checkpoint.hpp"

#include <cmath>
#include <filesystem>

#include "daf/io/atomic_file.hpp"
#include "daf/model/model_file.hpp"

namespace daf::model {

Checkpoint::Checkpoint(const std::string& out_dir, nlohmann::json run_key)
    : out_(out_dir), dir_(out_dir + "/checkpoint"), key_(std::move(run_key)) {}

void Checkpoint::open() {
  state_ = read_json_or_null(dir_ + "/state.json");
  if (!resuming()) return;
  if (state_.at("run_key") != key_)
    throw ModelError(dir_ + ": a checkpoint of a different config or dataset; remove it or train into another --out");
  epochs_done_ = state_.at("epochs_done");
  seconds_ = state_.at("seconds");
  history_ = state_.at("history");
}

bool Checkpoint::finished() const {
  const auto manifest = read_json_or_null(out_ + "/manifest.json");
  return !manifest.is_null() && manifest.value("run_key", nlohmann::json()) == key_;
}

void Checkpoint::write_state(int epochs_done, double epoch_seconds, nlohmann::json record) {
  epochs_done_ = epochs_done;
  seconds_ += epoch_seconds;
  history_.push_back(std::move(record));
  io::write_file_atomically(
      dir_ + "/state.json",
      nlohmann::json{{"run_key", key_}, {"epochs_done", epochs_done_}, {"seconds", seconds_}, {"history", history_}}.dump() + "\n");
}

void Checkpoint::remove() const { std::filesystem::remove_all(dir_); }

double cosine_learning_rate(double base, double final_fraction, int epoch, int epochs) {
  const double cosine = 0.5 * (1 + std::cos(M_PI * epoch / epochs));
  return base * (final_fraction + (1 - final_fraction) * cosine);
}

}  // namespace daf::model
