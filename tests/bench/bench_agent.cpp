// The agent's planning per step on a 200 x 200 grid at 0.1 m (20 m) holding
// a 10 x 8 m room with furniture: the cost grid (distance transform), grid
// A* across the room, OMPL PRM* with its 50 ms budget, a whole decision of
// the paper's rules, and one of the belief search (view, room, posterior,
// viewpoint costs by Dijkstra, A* to the chosen one).
#include <benchmark/benchmark.h>

#include "daf/agent/search_policy.hpp"

namespace {

using namespace daf::agent;

Grid room() {
  Grid g;
  g.width = g.height = 200;
  g.origin = {-5, -6};
  g.cells.assign(200 * 200, kUnknown);
  const auto box = [&](double x0, double y0, double x1, double y1, std::uint8_t v) {
    for (int r = 0; r < 200; ++r)
      for (int c = 0; c < 200; ++c) {
        const auto p = g.centre_of({c, r});
        if (p.x() >= x0 && p.x() <= x1 && p.y() >= y0 && p.y() <= y1) g.cells[g.index(c, r)] = v;
      }
  };
  box(-0.1, -0.1, 10.1, 8.1, kOccupied);
  box(0, 0, 10, 8, kFree);
  box(2, 0, 2.6, 5, kOccupied);  // a counter
  box(5, 3, 6.5, 4, kOccupied);  // a table
  box(7, 6, 10, 8, kUnknown);    // not yet seen
  return g;
}

void BM_CostGrid(benchmark::State& state) {
  const auto g = room();
  for (auto _ : state) benchmark::DoNotOptimize(CostGrid(g).clearance(10, 10));
}

void BM_AStar(benchmark::State& state) {
  const CostGrid g(room());
  GridAStar a;
  for (auto _ : state) benchmark::DoNotOptimize(a.plan(g, {0.5, 0.5}, {9.5, 7.5}, 0.3));
}

void BM_OmplPrmStar(benchmark::State& state) {
  const CostGrid g(room());
  OmplPlanner p;
  for (auto _ : state) benchmark::DoNotOptimize(p.plan(g, {0.5, 0.5}, {9.5, 7.5}, 0.3));
}

// Decisions of one policy as the agent walks a short line, the sound pointing across the room.
void decisions(benchmark::State& state, const PolicyConfig& c) {
  const auto g = room();
  SoundBelief s;
  s.category_prob[4] = 0.9f;
  s.position = Eigen::Vector2d(9, 7);
  SearchPolicy p(c);
  p.reset(2);
  double x = 0.5;
  for (auto _ : state) {
    benchmark::DoNotOptimize(p.decide({x, 0.5, 0.5}, g, {}, s, nullptr).move);
    x = x > 1.5 ? 0.5 : x + 0.01;
  }
}

void BM_Decision(benchmark::State& state) { decisions(state, PolicyConfig{}); }

void BM_BeliefDecision(benchmark::State& state) {
  PolicyConfig c;
  c.belief_search = true;
  c.detection.range_max_m = {1.0, 2.0, 3.0, 4.0, 1e9};  // models/seg's by range
  c.detection.p_detected = {0.63, 0.56, 0.40, 0.26, 0.19};
  decisions(state, c);
}

}  // namespace

BENCHMARK(BM_CostGrid)->Name("agent/cost_grid_200x200")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AStar)->Name("agent/astar_across_the_room")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OmplPrmStar)->Name("agent/ompl_prmstar_50ms_budget")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Decision)->Name("agent/decision_per_step")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BeliefDecision)->Name("agent/belief_decision_per_step")->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
