#pragma once
// The paper's Table II figures for any method: position error (m) and
// category / material accuracy, from per-instance estimates. No Torch here.
#include <array>
#include <vector>

#include <nlohmann/json.hpp>

#include "daf/model/sound_dataset.hpp"
#include "daf/taxonomy.hpp"

namespace daf::model {

// One method's answer for one sound.
struct SoundEstimate {
  std::array<float, 2> ego{};           // egocentric position, m
  std::array<float, kNumCategories> category{};     // scores: higher is likelier (logits or probabilities)
  std::array<float, kNumMaterials> material{};
};

struct SoundMetrics {
  double position_error_mean_m = 0, position_error_median_m = 0;
  double category_top1 = 0, category_top3 = 0, material_top1 = 0;
  std::size_t count = 0;
};

// estimates[k] answers dataset instance indices[k].
SoundMetrics score(const std::vector<SoundEstimate>& estimates, const SoundDataset& data,
                   const std::vector<std::size_t>& indices);
nlohmann::json to_json(const SoundMetrics& m);

// The `k` best-scored classes, best first.
std::vector<int> top_k(const float* scores, int n, int k);

// Probabilities of `n` logits (max-shifted, so large logits do not overflow).
std::vector<float> softmax(const float* logits, int n);

}  // namespace daf::model
