// The simulator's sound path on one core: a binaural RIR (order-3 image
// sources through the KEMAR HRIRs, diffuse tail, band split), the modal
// synthesis of an impact, and a whole trial sound at the agent.
#include <benchmark/benchmark.h>

#include "daf/sim/binaural_rir.hpp"
#include "daf/sim/impact_synthesis.hpp"
#include "daf/sim/trial.hpp"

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

}  // namespace

BENCHMARK(BM_BinauralRir)->Name("sim/binaural_rir_order3")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ImpactSynthesis)->Name("sim/impact_synthesis")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TrialSound)->Name("sim/trial_sound_at_agent")->Unit(benchmark::kMillisecond)->Iterations(64);

BENCHMARK_MAIN();
