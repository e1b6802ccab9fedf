// The simulator, on one core unless a benchmark says threads: the sound
// path (a binaural RIR of order-3 image sources through the KEMAR HRIRs with
// a diffuse tail, the modal synthesis of an impact, a whole trial sound at
// the agent), the RGB-D render of a view (256 x 256 on 1 and 2 threads, the
// benchmark's 300 x 300), an action step, and the set-up of an episode
// (trial, sound, optimal references).
#include <benchmark/benchmark.h>

#include "daf/sim/binaural_rir.hpp"
#include "daf/sim/impact_synthesis.hpp"
#include "daf/sim/episode.hpp"
#include "daf/sim/trial.hpp"
#include "daf/sim/vector_env.hpp"

namespace {

using namespace daf::sim;

const std::string kConfig = DAF_SIM_CONFIG_DIR;

void BM_BinauralRir(benchmark::State& state) {
  static const Hrtf hrtf;
  const auto room = ShoeboxRoom::from_materials({7, 5, 2.8}, "ParquetOnConcrete", "PlasterSmooth", "AcousticCeilingTiles");
  for (auto _ : state) {
    auto h = binaural_room_impulse_response(room, {1.5, 1.2, 0.05}, {5, 3.5, 1.5}, 0.4, hrtf);
    benchmark::DoNotOptimize(h.left.data());
  }
}

void BM_ImpactSynthesis(benchmark::State& state) {
  const auto object = load_mode_table("ceramic", 2), floor = load_mode_table("hardwood", 3);
  ImpactOptions o;
  o.mass_kg = 0.3;
  o.resonance = 0.63;
  std::mt19937_64 rng(1);
  for (auto _ : state) benchmark::DoNotOptimize(synthesize_impact(object, floor, o, rng).samples.data());
}

void BM_TrialSound(benchmark::State& state) {
  static const Hrtf hrtf;
  static const auto family = RoomFamily::load(kConfig + "/kitchen.yaml");
  static const auto catalog = ObjectCatalog::load(kConfig + "/objects.yaml");
  std::uint64_t seed = 0;
  for (auto _ : state) {
    const auto scene = make_scene(family, static_cast<int>(seed % 32));
    const auto trial = sample_trial(scene, catalog, seed++);
    benchmark::DoNotOptimize(render_trial_sound(trial, scene, catalog, hrtf).interleaved.data());
  }
}

const EpisodeWorld& world() {
  static const auto w = EpisodeWorld::load(kConfig, {"kitchen", "study"});
  return w;
}

// Renders the start views of eight episodes' rooms in turn: furniture,
// target and distractors, textured and lit.
void BM_RenderView(benchmark::State& state) {
  EpisodeConfig c;
  c.camera.width = c.camera.height = static_cast<int>(state.range(0));
  std::vector<std::unique_ptr<Episode>> eps;
  for (std::size_t i = 0; i < 8; ++i) eps.push_back(std::make_unique<Episode>(world(), c, 1, i));
  std::vector<std::unique_ptr<RgbdRenderer>> renderers;
  for (const auto& e : eps) renderers.push_back(std::make_unique<RgbdRenderer>(e->scene(), e->objects(), scene_look(e->scene())));
  RgbdImage img;
  std::size_t k = 0;
  for (auto _ : state) {
    const auto& e = *eps[k % eps.size()];
    renderers[k % eps.size()]->render(c.camera, e.camera(), img, static_cast<int>(state.range(1)));
    benchmark::DoNotOptimize(img.rgb.data());
    ++k;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * state.range(0) * state.range(0));
  state.SetLabel(std::to_string(state.range(1)) + " thread(s)");
}

// One action of an episode: the move and the new view.
void BM_EpisodeStep(benchmark::State& state) {
  Episode ep(world(), EpisodeConfig{}, 1, 0);
  int k = 0;
  for (auto _ : state) {
    if (ep.done() || ep.step() >= 190) {
      state.PauseTiming();
      ep = Episode(world(), EpisodeConfig{}, 1, static_cast<std::size_t>(++k));
      state.ResumeTiming();
    }
    ep.act(k % 3 == 0 ? Action::MoveForward : Action::TurnLeft);
    benchmark::DoNotOptimize(ep.view().rgb.data());
  }
}

void BM_EpisodeSetup(benchmark::State& state) {
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(Episode(world(), EpisodeConfig{}, 2, i++).reference());
}

// The actions of environment k at vector step t, over the first `m` actions
// (3: moves and turns, 4: with found): a fixed formula that
// tools/bench_python.py repeats, so both take the same actions.
std::vector<std::int64_t> bench_actions(std::size_t n, std::int64_t t, std::int64_t m) {
  std::vector<std::int64_t> a(n);
  for (std::size_t k = 0; k < n; ++k) {
    const auto kk = static_cast<std::int64_t>(k);
    a[k] = (7 * t + 3 * kk + (t * kk) % 5) % m;
  }
  return a;
}

// Steps a second of N environments at a resolution on both cores (2
// threads), resets included: args (N, side, claims, flat shading). With claims, a found is
// one action in four, so two claims end an episode in about 8 actions and
// resets weigh heavily; without, the agent only moves and turns and episodes
// run their 200 actions (the step's own cost).
void BM_VectorStep(benchmark::State& state) {
  VectorEnvConfig c;
  c.envs = static_cast<std::size_t>(state.range(0));
  c.episode.camera.width = c.episode.camera.height = static_cast<int>(state.range(1));
  c.episode.split = "train";
  c.episode.camera.textured = state.range(3) == 0;
  c.threads = 2;
  VectorEnv env(world(), c);
  env.reset(1);
  const bool claims = state.range(2) != 0;
  std::int64_t resets = 0, t = 0;
  for (auto _ : state) {
    const auto a = bench_actions(c.envs, t++, claims ? 4 : 3);
    env.step(a.data(), a.size());
    for (const auto m : env.buffers().reset_mask) resets += m;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * state.range(0));
  state.counters["resets_per_step"] = benchmark::Counter(static_cast<double>(resets) / static_cast<double>(state.iterations() * state.range(0)));
  state.SetLabel(std::string(claims ? "random over 4 actions" : "moves and turns only") + (c.episode.camera.textured ? "" : ", flat"));
}

// One environment's reset (Episode::reset: the trial, its references, its
// sound and first view), on one thread, over consecutive episodes.
void BM_EpisodeReset(benchmark::State& state) {
  EpisodeConfig c;
  c.split = "train";
  c.camera.width = c.camera.height = static_cast<int>(state.range(0));
  Episode ep(world(), c, 3, 0);
  std::size_t i = 1;
  for (auto _ : state) {
    ep.reset(3, i++);
    benchmark::DoNotOptimize(ep.view().rgb.data());
  }
}

}  // namespace

BENCHMARK(BM_RenderView)->Name("sim/render_rgbd_size_threads")->Args({256, 1})->Args({256, 2})->Args({300, 1})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_EpisodeStep)->Name("sim/episode_step")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EpisodeSetup)->Name("sim/episode_setup")->Unit(benchmark::kMillisecond)->Iterations(20);
BENCHMARK(BM_EpisodeReset)->Name("sim/episode_reset")->Arg(128)->Arg(300)->Unit(benchmark::kMillisecond)->Iterations(100);
BENCHMARK(BM_VectorStep)->Name("sim/vector_step_envs_side_claims_flat")
    ->ArgsProduct({{1, 2, 4, 8, 16}, {64, 128, 300}, {0, 1}, {0}})->ArgsProduct({{2, 8, 16}, {128, 300}, {0}, {1}})
    ->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_BinauralRir)->Name("sim/binaural_rir_order3")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ImpactSynthesis)->Name("sim/impact_synthesis")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TrialSound)->Name("sim/trial_sound_at_agent")->Unit(benchmark::kMillisecond)->Iterations(64);

BENCHMARK_MAIN();
