#pragma once
// The per-channel features of a clip as arrays: |STFT| (channels x 257 x
// frames) and the Welch PSD (channels x 129), scipy's conventions
// (spectral.hpp). Channels run on up to `threads` threads.
#include "daf/io/npy.hpp"
#include "daf/audio/wav.hpp"

namespace daf::audio {

struct Features {
  io::NpyArray stft;
  io::NpyArray psd;
};

Features compute_features(const Audio& audio, int threads = 1);
// Into `out`, reusing its memory: repeated calls on clips of one length allocate nothing.
void compute_features(const Audio& audio, Features& out, int threads = 1);

}  // namespace daf::audio
