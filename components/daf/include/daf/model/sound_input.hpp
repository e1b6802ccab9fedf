#pragma once
// What the DAF sees of a binaural clip (no Torch here):
//  - the encoder's input: the log-magnitude STFT (scipy's, Hann 512, hop 128)
//    aligned on the sound's onset, pooled to `bands` x `frames` per ear; the
//    authors feed 2 x 256 x 600 to a ResNet-50, which 2 CPU cores cannot train;
//  - the interaural cross-correlation of the onset (lags +-max_lag samples):
//    magnitude spectra drop the phase, and with it the interaural time
//    difference, the main azimuth cue of the direct sound;
//  - the Welch PSD of each ear (scipy's defaults), the generator's target;
//  - optionally the Welch PSDs of the onset alone over a few windows (the
//    direct sound and first reflections): beside the whole clip's, their
//    levels tell the direct-to-reverberant ratio per band, a cue of range.
#include <vector>
#include <string>
#include <vector>

#include "daf/audio/wav.hpp"

namespace daf::model {

struct InputSpec {
  int bands = 64;          // STFT bins 0..255 averaged in groups of 256 / bands
  int frames = 64;         // pooled frames after the onset
  int frame_pool = 6;      // STFT frames per pooled frame: 64 x 6 x 128 samples = 1.11 s
  double onset_db = -30;   // onset: the first STFT frame (and, for the correlation, the
                           // first 128-sample stretch) within this of the loudest
  int xcorr_window = 256;  // samples from the onset correlated between the ears: the
                           // direct sound, before reflections blur the delay
  int max_lag = 32;        // +-0.73 ms at 44.1 kHz, beyond the head's largest ITD
  double log_floor = 1e-3; // log(|X| + floor), as the authors
  // Samples of each onset PSD (none by default; each >= 256), from 128
  // samples before the onset stretch (the first 128 samples whose energy
  // comes within onset_db of the loudest; it begins up to 128 samples before
  // the sound), so that Welch's Hann windows do not fade out the direct sound. Measured on data/default (docs/daf.md): 512 and 1024
  // together predict ln(range) with R^2 0.57, the clip's level alone 0.06.
  std::vector<int> onset_windows;

  int spec_size() const { return 2 * bands * frames; }
  int xcorr_size() const { return 2 * max_lag + 1; }
  int spectra_size() const { return 258 * (1 + static_cast<int>(onset_windows.size())); }  // SoundInput::psd
  std::string describe() const;  // one line for manifests and errors
};

struct SoundInput {
  std::vector<float> spec;   // 2 x bands x frames, C order
  std::vector<float> xcorr;  // 2 max_lag + 1, lag = left delay - right delay
  std::vector<float> psd;    // 2 x 129, raw density (V^2/Hz); then 2 x 129 per onset
                             // window (spectra_size() in all)
};

// Computes all three; the clip must pass check_clip first.
SoundInput make_sound_input(const audio::Audio& audio, const InputSpec& spec = {});

}  // namespace daf::model
