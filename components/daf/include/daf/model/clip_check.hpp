#pragma once
// What the DAF accepts as a sound: binaural, at the model's sample rate,
// finite, audible, not clipped, long enough for one STFT frame. Each
// violation is a ClipError whose message names it.
#include <stdexcept>
#include <string>

#include "daf/audio/wav.hpp"

namespace daf::model {

class ClipError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ClipLimits {
  int sample_rate = 44100;
  std::size_t min_frames = 512;        // one STFT frame (Hann 512)
  double silence_rms = 1e-6;           // below this the clip holds no sound (-120 dBFS)
  // Clipping is a flat top: many samples stuck at one peak magnitude at full
  // scale. (Float clips may exceed 1.0 without being clipped.)
  double clip_level = 0.99;            // peaks below this cannot be clipped
  double max_clipped_fraction = 1e-4;  // more samples at the peak than this: saturated
};

// Throws ClipError naming the first problem found.
void check_clip(const audio::Audio& audio, const ClipLimits& limits = {});

}  // namespace daf::model
