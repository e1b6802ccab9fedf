// The DAF's features of a 2-channel 2 s clip: |STFT| and Welch PSD of both
// channels per call, on one thread and on two, and on each compiled path
// (./daf bench compares with scipy timed on the same clip).
#include <benchmark/benchmark.h>

#include <random>

#include "daf/audio/features.hpp"
#include "daf/audio/spectral.hpp"

namespace {

daf::audio::Audio clip() {
  daf::audio::Audio a;
  a.channels = 2;
  a.samples.resize(2 * 88200);
  std::mt19937 rng(1);
  std::normal_distribution<float> n(0.f, 0.3f);
  for (auto& s : a.samples) s = n(rng);
  return a;
}

void BM_Features(benchmark::State& state) {
  const auto a = clip();
  daf::audio::Features f;  // reused, as a training loop or a node would
  for (auto _ : state) {
    daf::audio::compute_features(a, f, static_cast<int>(state.range(0)));
    benchmark::DoNotOptimize(f.psd.data.data());
  }
}

// One thread on each compiled path: 0 the best the CPU has, 1 AVX2, 2 the
// portable loops (the same bits).
void BM_FeaturesPath(benchmark::State& state) {
  using daf::audio::SimdPath;
  const SimdPath paths[] = {SimdPath::best, SimdPath::avx2, SimdPath::portable};
  daf::audio::use_simd_path(paths[state.range(0)]);
  state.SetLabel(daf::audio::simd_path_in_use());
  const auto a = clip();
  daf::audio::Features f;
  for (auto _ : state) {
    daf::audio::compute_features(a, f, 1);
    benchmark::DoNotOptimize(f.psd.data.data());
  }
  daf::audio::use_simd_path(SimdPath::best);
}

// Each half alone, one channel: where the time goes.
void BM_Stft(benchmark::State& state) {
  const auto a = clip();
  std::vector<float> out(257 * daf::audio::stft_frames(88200));
  for (auto _ : state) {
    daf::audio::stft_magnitude_into(a.samples.data(), 88200, 2, out.data());
    benchmark::DoNotOptimize(out.data());
  }
}

void BM_Welch(benchmark::State& state) {
  const auto a = clip();
  std::vector<float> out(129);
  for (auto _ : state) {
    daf::audio::welch_psd_into(a.samples.data(), 88200, 2, 44100, out.data());
    benchmark::DoNotOptimize(out.data());
  }
}

}  // namespace

BENCHMARK(BM_Stft)->Name("features/stft_1ch_2s")->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_Welch)->Name("features/welch_1ch_2s")->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_Features)->Name("features/stft_and_welch_2ch_2s/threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_FeaturesPath)->Name("features/stft_and_welch_2ch_2s/path")->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
