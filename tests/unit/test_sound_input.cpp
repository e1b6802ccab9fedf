// What the DAF accepts and sees of a sound: each bad clip named, the
// interaural delay of a hand-made source read off the correlation, and the
// onset alignment that makes the input independent of when the sound began.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "daf/audio/spectral.hpp"
#include "daf/model/clip_check.hpp"
#include "daf/model/sound_input.hpp"

namespace {

using namespace daf::model;
using daf::audio::Audio;

// A decaying noise burst at `start`, the left ear `delay` samples later.
Audio burst(std::size_t start, int delay, std::size_t frames = 44100) {
  Audio a{44100, 2, std::vector<float>(2 * frames, 0.0f)};
  std::mt19937 rng(2);
  std::normal_distribution<float> n(0, 0.2f);
  std::vector<float> src(frames, 0.0f);
  for (std::size_t i = start; i < frames; ++i) src[i] = n(rng) * std::exp(-static_cast<float>(i - start) / 4000.0f);
  for (std::size_t i = 0; i < frames; ++i) {
    a.samples[2 * i + 1] = src[i];
    const long j = static_cast<long>(i) - delay;
    a.samples[2 * i] = j >= 0 && j < static_cast<long>(frames) ? 0.7f * src[static_cast<std::size_t>(j)] : 0.0f;
  }
  return a;
}

void expect_rejected(const Audio& a, const std::string& needle) {
  try {
    check_clip(a);
    ADD_FAILURE() << "accepted; expected '" << needle << "'";
  } catch (const ClipError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(ClipCheck, NamesEachProblem) {
  const auto good = burst(3000, 0);
  EXPECT_NO_THROW(check_clip(good));
  Audio mono{44100, 1, std::vector<float>(good.samples.begin(), good.samples.begin() + 44100)};
  expect_rejected(mono, "needs 2 channels (binaural), got 1");
  auto rate = good;
  rate.sample_rate = 48000;
  expect_rejected(rate, "sample rate 48000 Hz, the model needs 44100");
  expect_rejected(Audio{44100, 2, std::vector<float>(2 * 300, 0.1f)}, "300 frames, shorter than one STFT frame (512)");
  auto nan = good;
  nan.samples[2 * 700 + 1] = std::nanf("");
  expect_rejected(nan, "sample 700 of channel 1 is nan");
  expect_rejected(Audio{44100, 2, std::vector<float>(2 * 44100, 0.0f)}, "silence");
  auto clipped = good;
  for (std::size_t i = 0; i < 400; ++i) clipped.samples[2 * (5000 + i)] = 1.0f;
  expect_rejected(clipped, "clipped: 400 samples");
  // Louder than full scale but not flat-topped: a float recording, accepted.
  auto loud = good;
  for (auto& s : loud.samples) s *= 8;
  EXPECT_NO_THROW(check_clip(loud));
}

TEST(SoundInput, CorrelationPeaksAtTheInterauralDelay) {
  const InputSpec spec;
  for (int delay : {-20, -7, 0, 12, 25}) {
    const auto in = make_sound_input(burst(10000, delay), spec);
    ASSERT_EQ(in.xcorr.size(), 65u);
    const auto peak = std::max_element(in.xcorr.begin(), in.xcorr.end()) - in.xcorr.begin();
    EXPECT_EQ(peak - spec.max_lag, delay);
    // The same source in both ears: near 1, less the part of the window the delay shifts out.
    EXPECT_GT(in.xcorr[static_cast<std::size_t>(peak)], 0.9 * (1 - std::abs(delay) / 256.0));
  }
}

TEST(SoundInput, OnsetAlignedSoStartTimeDoesNotMatter) {
  const InputSpec spec;
  // Starts 1024 samples (8 hops) apart: whole STFT frames, so the aligned inputs agree.
  const auto a = make_sound_input(burst(4096, 5, 50000), spec), b = make_sound_input(burst(5120, 5, 51024), spec);
  ASSERT_EQ(a.spec.size(), static_cast<std::size_t>(spec.spec_size()));
  double worst = 0;
  for (std::size_t k = 0; k < a.spec.size(); ++k) worst = std::max(worst, std::abs(static_cast<double>(a.spec[k] - b.spec[k])));
  EXPECT_LT(worst, 1e-4);
  for (std::size_t k = 0; k < a.xcorr.size(); ++k) EXPECT_NEAR(a.xcorr[k], b.xcorr[k], 1e-5);
  // Before the onset nothing is heard: the input starts with the sound, not with silence.
  EXPECT_GT(a.spec[static_cast<std::size_t>(10 * spec.frames)], std::log(spec.log_floor) + 1);
}

TEST(SoundInput, OnsetPsdsAreWelchOfTheOnsetAlone) {
  InputSpec spec;
  spec.onset_windows = {512, 1024};
  const std::size_t start = 20000;
  const auto clip = burst(start, 0);
  const auto in = make_sound_input(clip, spec);
  ASSERT_EQ(in.psd.size(), 3 * 258u);
  for (std::size_t k = 0; k < 2; ++k) {
    // The window is Welch's PSD, each ear, of the samples from 128 before
    // the onset stretch, which begins up to 128 samples before the burst.
    const auto len = static_cast<std::size_t>(spec.onset_windows[k]);
    const float* got = in.psd.data() + 258 * (k + 1);
    std::vector<float> expect_l(129), expect_r(129);
    double best = 1e300;
    long best_shift = 0;
    for (long shift = -270; shift <= -120; ++shift) {
      const std::size_t from = static_cast<std::size_t>(static_cast<long>(start) + shift);
      daf::audio::welch_psd_into(clip.samples.data() + 2 * from, len, 2, 44100, expect_l.data());
      daf::audio::welch_psd_into(clip.samples.data() + 2 * from + 1, len, 2, 44100, expect_r.data());
      double worst = 0;
      for (int b = 1; b < 128; ++b)
        worst = std::max({worst, std::abs(got[b] / expect_l[b] - 1.0), std::abs(got[129 + b] / expect_r[b] - 1.0)});
      if (worst < best) best = worst, best_shift = shift;
    }
    EXPECT_LT(best, 1e-4) << "window " << len << ", best at " << best_shift;
    EXPECT_GE(best_shift, -256);
    EXPECT_LE(best_shift, -128);
    // A decaying burst: its onset is louder than the clip on average, in every band.
    for (int b = 5; b < 120; b += 10) EXPECT_GT(got[129 + b], 3 * in.psd[129 + b]) << "window " << len << " bin " << b;
  }
  // Without the windows the input is unchanged.
  const auto plain = make_sound_input(clip, InputSpec{});
  ASSERT_EQ(plain.psd.size(), 258u);
  for (int k = 0; k < 258; ++k) EXPECT_EQ(plain.psd[k], in.psd[k]);
}

}  // namespace
