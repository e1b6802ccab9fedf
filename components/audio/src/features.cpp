#include "daf/audio/features.hpp"

#include <thread>

#include "daf/audio/spectral.hpp"

namespace daf::audio {

void compute_features(const Audio& audio, Features& f, int threads) {
  const std::size_t c = static_cast<std::size_t>(audio.channels), n = audio.frames();
  const std::size_t frames = stft_frames(n), stft_size = 257 * frames;
  f.stft.shape = {c, 257, frames};
  f.psd.shape = {c, 129};
  f.stft.data.resize(c * stft_size);
  f.psd.data.resize(c * 129);
  // Each channel straight from the interleaved samples into its slice.
  auto work = [&](std::size_t k) {
    stft_magnitude_into(audio.samples.data() + k, n, c, f.stft.data.data() + k * stft_size);
    welch_psd_into(audio.samples.data() + k, n, c, audio.sample_rate, f.psd.data.data() + k * 129);
  };
  std::vector<std::thread> pool;
  for (std::size_t k = 0; k < c; ++k) {
    if (threads > 1 && k + 1 < c && pool.size() + 1 < static_cast<std::size_t>(threads))
      pool.emplace_back(work, k);
    else
      work(k);
  }
  for (auto& t : pool) t.join();
}

Features compute_features(const Audio& audio, int threads) {
  Features f;
  compute_features(audio, f, threads);
  return f;
}

}  // namespace daf::audio
