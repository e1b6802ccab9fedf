#pragma once
// A `dafctl dataset` directory as arrays ready for training and evaluation:
// each instance's labels (from index.jsonl) and its SoundInput, computed
// once and cached in DIR/cache/ as .npy (rebuilt when the input spec or the
// index changes). No Torch here.
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "daf/model/sound_input.hpp"

namespace daf::model {

struct SoundLabel {
  int category = 0, material = 0;
  std::array<float, 2> ego{};     // egocentric (x forward, y left), m
  std::array<float, 2> world{};   // global position, m
  std::array<double, 3> agent{};  // x, y, yaw (rad)
  std::string split, family, room, wav;
};

struct SoundDataset {
  std::string dir;
  InputSpec spec;
  std::vector<SoundLabel> labels;
  std::vector<float> spec_data, xcorr_data, psd_data;  // N x spec_size, N x xcorr_size, N x spectra_size

  std::size_t size() const { return labels.size(); }
  const float* spec_of(std::size_t i) const { return spec_data.data() + i * static_cast<std::size_t>(spec.spec_size()); }
  const float* xcorr_of(std::size_t i) const { return xcorr_data.data() + i * static_cast<std::size_t>(spec.xcorr_size()); }
  const float* psd_of(std::size_t i) const { return psd_data.data() + i * static_cast<std::size_t>(spec.spectra_size()); }
  std::vector<float> spectra_of(std::size_t i) const { return {psd_of(i), psd_of(i) + spec.spectra_size()}; }
  // Indices whose split is `split` ("" = all).
  std::vector<std::size_t> indices(const std::string& split) const;
};

using LoadProgress = std::function<void(std::size_t done, std::size_t total)>;

// Throws std::runtime_error naming the file on a missing or malformed index
// or WAV; each clip must pass check_clip.
SoundDataset load_sound_dataset(const std::string& dir, const InputSpec& spec = {}, int threads = 1,
                                const LoadProgress& progress = {});

}  // namespace daf::model
