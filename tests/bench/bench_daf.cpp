// The DAF's costs on this machine: the loss map (the shipped generator, and
// a 512-wide one of the authors' shape for scale), the matrix-multiply rate
// it is measured against, one encoder pass, gradient inversion and the
// position refinement of one sound. Threads: the benchmark's argument.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "daf/model/belief_renderer.hpp"
#include "daf/model/clip_check.hpp"
#include "daf/model/inference.hpp"
#include "daf/model/inversion.hpp"
#include "daf/model/loss_map.hpp"

namespace {

using namespace daf::model;
const std::string kModel = std::string(DAF_SOURCE_DIR) + "/models/daf";

DafModel& shipped() {
  static DafModel m = DafModel::load(kModel);
  return m;
}

// A random sound's inference and PSD: timing does not depend on content.
struct Probe {
  Inference inf;
  std::vector<float> psd;
};
Probe probe(const DafModel& m) {
  Probe p;
  std::mt19937 rng(3);
  std::normal_distribution<float> n;
  for (auto& v : p.inf.estimate.category) v = n(rng);
  for (auto& v : p.inf.estimate.material) v = n(rng);
  p.inf.mu.resize(static_cast<std::size_t>(m.config.latent_dim));
  for (auto& v : p.inf.mu) v = n(rng);
  p.psd.resize(static_cast<std::size_t>(m.config.input.spectra_size()));  // with the onset PSDs, if the model reads them
  for (auto& v : p.psd) v = 1e-6f * std::exp(n(rng));
  return p;
}

void BM_LossMap(benchmark::State& state) {
  configure_torch(static_cast<int>(state.range(0)));
  auto& m = shipped();
  const LossMapRenderer r(m);
  const auto p = probe(m);
  for (auto _ : state) benchmark::DoNotOptimize(r.render(p.inf, p.psd, {}).values.data());
  state.counters["GFLOP/s"] = benchmark::Counter(r.flops_per_map() * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
}

// A decaying noise burst of 1.5 s: the cost depends on the length only.
daf::audio::Audio noise_burst() {
  daf::audio::Audio clip{44100, 2, std::vector<float>(2 * 66150)};
  std::mt19937 rng(5);
  std::normal_distribution<float> n;
  for (std::size_t i = 0; i < clip.samples.size(); ++i) clip.samples[i] = 0.3f * n(rng) * std::exp(-static_cast<float>(i / 2) / 8000.f);
  return clip;
}

// A clip to a loss map, every step the Python binding's Model.loss_map takes
// (clip check, features, encoder, map): what tools/bench_python.py compares
// it with.
void BM_SoundToLossMap(benchmark::State& state) {
  configure_torch(static_cast<int>(state.range(0)));
  auto& m = shipped();
  const LossMapRenderer r(m);
  const auto clip = noise_burst();
  for (auto _ : state) {
    check_clip(clip);
    const auto input = make_sound_input(clip, m.config.input);
    benchmark::DoNotOptimize(r.render(infer(m, input), input.psd, {}).values.data());
  }
}

// What daf_sound_perception does per sound since the belief (issue 15):
// checks, features, encoder, loss map and the published belief over the map.
void BM_SoundToBelief(benchmark::State& state) {
  configure_torch(static_cast<int>(state.range(0)));
  auto& m = shipped();
  const BeliefRenderer r(m);
  const auto clip = noise_burst();
  const auto recipe = published_recipe(m);
  for (auto _ : state) {
    check_clip(clip);
    const auto input = make_sound_input(clip, m.config.input);
    LossMap map;
    benchmark::DoNotOptimize(r.render(infer(m, input), input.psd, {}, recipe, &map).probability.data());
  }
}

// The whole generator, output layer and all, on the 10 000 cells: what the
// quadratic form saves.
void generator_on_grid(benchmark::State& state, DafModel& m) {
  configure_torch(static_cast<int>(state.range(0)));
  torch::NoGradGuard g;
  m.eval();
  const auto pos = torch::rand({10000, 2}) * 10 - 5;
  const auto mat = torch::softmax(torch::randn({1, 10}), 1).expand({10000, 10});
  const auto cat = torch::softmax(torch::randn({1, 30}), 1).expand({10000, 30});
  const auto z = torch::randn({1, m.config.latent_dim}).expand({10000, m.config.latent_dim});
  const auto y = torch::randn({1, m.config.target_size()});
  const double w = m.config.generator_width, in = m.config.embedding_size() + 10 + 30 + m.config.latent_dim;
  const double flops = 2.0 * 10000 * (in * w + 2 * m.config.generator_blocks * w * w + w * m.config.target_size());
  for (auto _ : state) {
    auto mse = (m.generator->forward(pos, mat, cat, z) - y).pow(2).mean(1);
    benchmark::DoNotOptimize(mse.data_ptr<float>());
  }
  state.counters["GFLOP/s"] = benchmark::Counter(flops * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
}

void BM_GeneratorOnGrid(benchmark::State& state) { generator_on_grid(state, shipped()); }

void BM_Generator512OnGrid(benchmark::State& state) {
  static DafModel wide = [] {
    ModelConfig c = shipped().config;
    c.generator_width = 512;
    return DafModel(c);
  }();
  generator_on_grid(state, wide);
}

// LibTorch's float matrix multiply at the loss map's shape and at a large square.
void BM_Matmul(benchmark::State& state) {
  configure_torch(static_cast<int>(state.range(0)));
  const long rows = state.range(1), inner = state.range(2);
  const auto a = torch::randn({rows, inner}), b = torch::randn({inner, inner});
  for (auto _ : state) benchmark::DoNotOptimize(torch::mm(a, b).data_ptr<float>());
  state.counters["GFLOP/s"] = benchmark::Counter(2.0 * rows * inner * inner * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
}

void BM_Encoder(benchmark::State& state) {
  configure_torch(static_cast<int>(state.range(0)));
  auto& m = shipped();
  const auto& s = m.config.input;
  InputBatch b{torch::randn({1, 2, s.bands, s.frames}), torch::randn({1, s.xcorr_size()}), torch::rand({1, 258})};
  for (auto _ : state) benchmark::DoNotOptimize(infer(m, b));
}

void BM_GradientInversion(benchmark::State& state) {
  configure_torch(1);
  auto& m = shipped();
  const auto p = probe(m);
  int evaluations = 0;
  for (auto _ : state) evaluations = invert_generator(m, p.psd).evaluations;
  state.counters["evaluations"] = evaluations;
}

void BM_Refinement(benchmark::State& state) {
  configure_torch(1);
  auto& m = shipped();
  const auto p = probe(m);
  const LossMapRenderer r(m);
  const auto map = r.render(p.inf, p.psd, {});
  int evaluations = 0;
  for (auto _ : state) evaluations = refine_position(m, p.inf, p.psd, map.minima).evaluations;
  state.counters["evaluations"] = evaluations;
}

void BM_Jacobian(benchmark::State& state) {
  configure_torch(1);
  auto& m = shipped();
  const auto p = torch::tensor({2.0f, 1.0f}), c = torch::randn({30}), mat = torch::randn({10}),
             z = torch::randn({m.config.latent_dim});
  for (auto _ : state) benchmark::DoNotOptimize(m.generator->jacobian(p, c, mat, z).second.data_ptr<float>());
}

}  // namespace

BENCHMARK(BM_Jacobian)->Name("daf/generator_jacobian_one_point")->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_LossMap)->Name("daf/loss_map_80x80/threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SoundToLossMap)->Name("daf/sound_to_loss_map/threads")->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SoundToBelief)->Name("daf/sound_to_belief/threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_GeneratorOnGrid)->Name("daf/full_generator_on_grid/threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Generator512OnGrid)->Name("daf/generator_512_on_grid/threads")->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);
BENCHMARK(BM_Matmul)->Name("torch/mm/threads/rows/inner")->Args({2, 10000, 64})->Args({2, 10000, 512})->Args({2, 1024, 1024})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Encoder)->Name("daf/encoder_one_sound/threads")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_GradientInversion)->Name("daf/gradient_inversion_one_sound")->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);
BENCHMARK(BM_Refinement)->Name("daf/refinement_one_sound")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
