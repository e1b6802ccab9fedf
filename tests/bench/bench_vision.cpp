// Vision per 256 x 256 frame: a mapping update (back-projection of every
// second pixel, occupancy and semantic evidence), candidate extraction, and
// the segmenter's forward pass on 1 and 2 threads (its speed does not depend
// on the weights, so an untrained network of the shipped architecture is
// timed when models/seg is absent).
#include <benchmark/benchmark.h>

#include <filesystem>

#include "daf/model/model_file.hpp"
#include "daf/model/torch_threads.hpp"
#include "daf/sim/episode.hpp"
#include "daf/vision/segmenter.hpp"
#include "daf/vision/top_down_map.hpp"

namespace {

using namespace daf;

struct Views {
  std::vector<sim::RgbdImage> images;
  std::vector<sim::CameraPose> poses;
  sim::CameraModel camera;
};

const Views& views() {
  static const Views v = [] {
    Views out;
    const auto world = sim::EpisodeWorld::load(DAF_SIM_CONFIG_DIR, {"kitchen", "study"});
    for (std::size_t i = 0; i < 6; ++i) {
      sim::Episode ep(world, sim::EpisodeConfig{}, 1, i);
      for (int k = 0; k < 4; ++k) {
        out.images.push_back(ep.view());
        out.poses.push_back(ep.camera());
        ep.act(sim::Action::TurnLeft);
      }
    }
    return out;
  }();
  return v;
}

void BM_MapUpdate(benchmark::State& state) {
  const auto& v = views();
  vision::MapConfig mc;
  mc.stride = static_cast<int>(state.range(0));
  vision::TopDownMap map(mc, {5, 5});
  const vision::Intrinsics k{v.camera.fx(), v.camera.fy(), v.camera.cx(), v.camera.cy()};
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& img = v.images[i % v.images.size()];
    const auto& p = v.poses[i % v.poses.size()];
    map.integrate({img.width, img.height, img.depth.data()}, k, {p.position, p.quaternion()}, img.category.data());
    ++i;
  }
}

void BM_Candidates(benchmark::State& state) {
  const auto& v = views();
  vision::TopDownMap map({}, {5, 5});
  const vision::Intrinsics k{v.camera.fx(), v.camera.fy(), v.camera.cx(), v.camera.cy()};
  for (std::size_t i = 0; i < v.images.size(); ++i)
    map.integrate({v.images[i].width, v.images[i].height, v.images[i].depth.data()}, k,
                  {v.poses[i].position, v.poses[i].quaternion()}, v.images[i].category.data());
  for (auto _ : state) benchmark::DoNotOptimize(map.candidates());
}

vision::Segmenter shipped_segmenter() {
  const std::string dir = std::string(DAF_SOURCE_DIR) + "/models/seg";
  return std::filesystem::exists(dir + "/manifest.json") ? vision::Segmenter::load(dir) : vision::Segmenter();
}

void BM_Segment(benchmark::State& state) {
  model::configure_torch(static_cast<int>(state.range(0)));
  vision::Segmenter seg = shipped_segmenter();
  const auto& v = views();
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& img = v.images[i++ % v.images.size()];
    benchmark::DoNotOptimize(seg.segment(img.rgb.data(), img.depth.data(), img.width, img.height, static_cast<int>(state.range(1))).labels.data());
  }
}

// The two-stage segmenter stage by stage, at the mapper's settings (2
// threads, scale 2): 0 the pixel network and the summary alone, 1 with the
// region classifier but no masks, 2 as shipped. The differences are the
// stages' costs.
void BM_SegmentStages(benchmark::State& state) {
  model::configure_torch(2);
  vision::Segmenter seg = shipped_segmenter();
  seg.use_classifier = state.range(0) >= 1;
  seg.use_mask = state.range(0) >= 2;
  const auto& v = views();
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& img = v.images[i++ % v.images.size()];
    benchmark::DoNotOptimize(seg.segment(img.rgb.data(), img.depth.data(), img.width, img.height, 2).labels.data());
  }
  // The regions the classifier meets per frame, from the pixel network's P(object) as the summary
  // gives it (classify_regions takes 1 - P(background) - P(furniture): the same but for rounding).
  seg.use_classifier = false;
  double regions = 0;
  for (const auto& img : v.images) {
    const auto s = seg.segment(img.rgb.data(), img.depth.data(), img.width, img.height, 2);
    regions += static_cast<double>(vision::object_regions(s.object_prob, s.width, s.height, 2, img.depth.data(), img.width).size());
  }
  state.counters["regions_per_frame"] = regions / static_cast<double>(v.images.size());
}

}  // namespace

BENCHMARK(BM_SegmentStages)->Name("vision/segment_stages")->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_MapUpdate)->Name("vision/map_update_stride")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Candidates)->Name("vision/candidates_200x200")->Unit(benchmark::kMillisecond);
// Args: threads, scale (1: probabilities at the frame's resolution, 2: at the network's 1/2, as the mapper uses).
BENCHMARK(BM_Segment)->Name("vision/segment_threads_scale")->Args({1, 1})->Args({1, 2})->Args({2, 2})->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
