// The agent's planning against cases worked out by hand: grid A* is optimal
// (octile distance in the open, the way through a gap) and collision-free,
// OMPL's simplified path is collision-free and within 10 % of A*'s length,
// the path follower's actions, and the search policy's decisions on
// scripted maps.
#include <gtest/gtest.h>

#include <cmath>

#include "daf/agent/search_policy.hpp"

namespace daf::agent {
namespace {

Grid open_grid(int n = 60) {
  Grid g;
  g.width = g.height = n;
  g.resolution = 0.1;
  g.cells.assign(static_cast<std::size_t>(n * n), kFree);
  return g;
}

// A wall along x = 3 m with a 1 m gap at y in [4, 5].
Grid wall_with_gap() {
  auto g = open_grid();
  for (int r = 0; r < g.height; ++r)
    if (r < 40 || r >= 50) g.cells[g.index(30, r)] = kOccupied;
  return g;
}

CostOptions plain() {
  CostOptions o;
  o.radius = 0.2;
  o.comfort = 0.2;  // no extra cost near obstacles: pure geometry
  return o;
}

// Every point of the path, sampled each 1 cm, is in a traversable cell
// (the first 0.15 m excepted: the start may sit in an inflated cell).
bool collision_free(const CostGrid& g, const Path& p) {
  for (std::size_t i = 1; i < p.points.size(); ++i) {
    const auto a = p.points[i - 1], b = p.points[i];
    const int n = static_cast<int>(std::ceil((b - a).norm() / 0.01)) + 1;
    for (int k = 0; k <= n; ++k) {
      const Eigen::Vector2d q = a + (b - a) * (static_cast<double>(k) / n);
      if (!g.traversable(q) && (q - p.points.front()).norm() > 0.15) {
        ADD_FAILURE() << "not traversable: (" << q.x() << ", " << q.y() << ")";
        return false;
      }
    }
  }
  return true;
}

// Plain Dijkstra over the same graph as GridAStar (8-connected, no corner
// cutting, the same step costs): the optimal cost A* must reach.
double dijkstra_cost(const CostGrid& g, const Eigen::Vector2i& s, const Eigen::Vector2i& t) {
  const auto& grid = g.grid();
  std::vector<double> d(grid.cells.size(), 1e18);
  std::vector<bool> done(grid.cells.size(), false);
  d[grid.index(s.x(), s.y())] = 0;
  static const int dc[8] = {1, -1, 0, 0, 1, 1, -1, -1}, dr[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  for (;;) {
    std::size_t best = grid.cells.size();
    for (std::size_t i = 0; i < d.size(); ++i)
      if (!done[i] && d[i] < 1e17 && (best == grid.cells.size() || d[i] < d[best])) best = i;
    if (best == grid.cells.size()) return 1e18;
    done[best] = true;
    const int c = static_cast<int>(best) % grid.width, r = static_cast<int>(best) / grid.width;
    if (c == t.x() && r == t.y()) return d[best];
    for (int k = 0; k < 8; ++k) {
      const int nc = c + dc[k], nr = r + dr[k];
      if (!g.traversable(nc, nr) || (k >= 4 && (!g.traversable(nc, r) || !g.traversable(c, nr)))) continue;
      const double w = (k < 4 ? 1.0 : std::sqrt(2.0)) * g.step_cost(nc, nr);
      d[grid.index(nc, nr)] = std::min(d[grid.index(nc, nr)], d[best] + w);
    }
  }
}

TEST(GridAStar, OctileDistanceInTheOpen) {
  const CostGrid g(open_grid(), plain());
  GridAStar astar;
  const auto p = astar.plan(g, {0.55, 0.55}, {3.55, 2.55}, 0.01);
  ASSERT_TRUE(p);
  // 30 cells in x, 20 in y: 20 diagonal steps and 10 straight ones.
  EXPECT_NEAR(p->length(), 0.1 * (20 * std::sqrt(2.0) + 10), 1e-9);
  EXPECT_EQ(p->points.size(), 31u);
}

TEST(GridAStar, ThroughTheGapAndNotThroughWalls) {
  const CostGrid g(wall_with_gap(), plain());
  GridAStar astar;
  const auto p = astar.plan(g, {1.05, 1.05}, {5.05, 1.05}, 0.01);
  ASSERT_TRUE(p);
  EXPECT_TRUE(collision_free(g, *p));
  // It must pass the wall's line x = 3 within the gap, shrunk by the radius.
  bool crossed = false;
  for (const auto& q : p->points)
    if (std::abs(q.x() - 3.05) < 0.06) {
      crossed = true;
      EXPECT_GE(q.y(), 4.0 + 0.2);
      EXPECT_LE(q.y(), 5.0 - 0.2);
    }
  EXPECT_TRUE(crossed);
  // Optimal on the grid: the cost plain Dijkstra finds (all steps cost 1 or
  // sqrt 2 here, so cost = length / resolution), and no shorter than the
  // Euclidean detour through the gap's lowest traversable point.
  EXPECT_NEAR(p->length() / 0.1, dijkstra_cost(g, {10, 10}, {50, 10}), 1e-9);
  const Eigen::Vector2d gap_low(3.05, 4.25);
  const double lower = (gap_low - Eigen::Vector2d(1.05, 1.05)).norm() + (Eigen::Vector2d(5.05, 1.05) - gap_low).norm();
  EXPECT_GE(p->length(), lower - 1e-9);
  // Closed: no path.
  auto closed = wall_with_gap();
  for (int r = 40; r < 50; ++r) closed.cells[closed.index(30, r)] = kOccupied;
  EXPECT_FALSE(astar.plan(CostGrid(closed, plain()), {1.05, 1.05}, {5.05, 1.05}, 0.01));
}

TEST(OmplPlanner, CollisionFreeAndWithinTenPercentOfAStar) {
  const CostGrid g(wall_with_gap(), plain());
  GridAStar astar;
  const auto a = astar.plan(g, {1.05, 1.05}, {5.05, 1.05}, 0.01);
  ASSERT_TRUE(a);
  for (const std::string name : {"prmstar", "rrtstar"}) {
    OmplOptions o;
    o.planner = name;
    o.time_limit_s = 0.5;
    OmplPlanner ompl(o);
    const auto p = ompl.plan(g, {1.05, 1.05}, {5.05, 1.05}, 0.01);
    ASSERT_TRUE(p) << name;
    EXPECT_TRUE(collision_free(g, *p)) << name;
    EXPECT_LE(p->length(), 1.10 * a->length()) << name << ": " << p->length() << " against A* " << a->length();
  }
}

TEST(PathFollower, ForwardWhenFacingElseTurnTowards) {
  Path p;
  p.points = {{0, 0}, {1, 0}, {2, 0}};
  EXPECT_EQ(follow(p, {0, 0, 0.1}), Move::Forward);
  EXPECT_EQ(follow(p, {0, 0, 0.6}), Move::Right);
  EXPECT_EQ(follow(p, {0, 0, -0.6}), Move::Left);
  EXPECT_EQ(follow(p, {0, 0, M_PI}), Move::Left);  // exactly behind: either way; left by convention (bearing +pi)
}

// A policy on an open, fully known 6 x 6 m room around (3, 3).
struct Scripted {
  Grid grid = open_grid();
  PolicyConfig config;
  SoundBelief sound;
  Scripted() {
    config.cost = plain();
    sound.category_prob.fill(0.001f);
    sound.category_prob[4] = 0.6f;  // box
    sound.category_prob[9] = 0.2f;  // cup
    sound.category_prob[1] = 0.1f;  // bottle
  }
};

TEST(SearchPolicy, ClaimsOnlyATargetCandidateInFront) {
  Scripted s;
  SearchPolicy p(s.config);
  p.reset(2);
  const AgentState a{2, 3, 0};
  EXPECT_EQ(p.decide(a, s.grid, {{{3.2, 3.1}, 4, 0.9f, 3}}, s.sound, nullptr).move, Move::Found);  // 1.2 m, 5 degrees
  p.reset(2);
  EXPECT_NE(p.decide(a, s.grid, {{{3.2, 3.1}, 20, 0.9f, 3}}, s.sound, nullptr).move, Move::Found);  // pen: not a top-3 category
  p.reset(2);
  const auto behind = p.decide(a, s.grid, {{{1.0, 3.0}, 4, 0.9f, 3}}, s.sound, nullptr);  // 1 m behind
  EXPECT_TRUE(behind.move == Move::Left || behind.move == Move::Right) << behind.reason;
  // Another category where the sound says the object is: a target too.
  p.reset(2);
  s.sound.position = Eigen::Vector2d(3.4, 3.2);
  EXPECT_EQ(p.decide(a, s.grid, {{{3.2, 3.1}, 20, 0.9f, 3}}, s.sound, nullptr).move, Move::Found);
  s.sound.position = Eigen::Vector2d(5.5, 1.0);  // 2.3 m away from it: not
  p.reset(2);
  EXPECT_NE(p.decide(a, s.grid, {{{3.2, 3.1}, 20, 0.9f, 3}}, s.sound, nullptr).move, Move::Found);
  s.sound.position.reset();
  // After a failed claim there, the same candidate is not claimed again.
  p.reset(2);
  ASSERT_EQ(p.decide(a, s.grid, {{{3.2, 3.0}, 4, 0.9f, 3}}, s.sound, nullptr).move, Move::Found);
  EXPECT_NE(p.decide(a, s.grid, {{{3.2, 3.0}, 4, 0.9f, 3}}, s.sound, nullptr).move, Move::Found);
}

// A learned segmenter gives a candidate a category distribution: it is a
// target when enough of it lies on the sound's top 3 (box, cup, bottle).
TEST(SearchPolicy, ClaimsAnUnsureCandidateByItsProbabilityOfATargetCategory) {
  Scripted s;
  SearchPolicy p(s.config);
  const AgentState a{2, 3, 0};
  CandidateObs c{{3.2, 3.1}, 20, 0.9f, 3};  // likeliest a pen
  c.category_prob.fill(0.5f / 27);
  c.category_prob[20] = 0.2f;
  c.category_prob[4] = c.category_prob[9] = c.category_prob[1] = 0.1f;  // 0.3 on the targets
  EXPECT_NEAR(c.probability_of({4, 9, 1}), 0.3, 1e-6);
  p.reset(2);
  EXPECT_EQ(p.decide(a, s.grid, {c}, s.sound, nullptr).move, Move::Found);
  c.category_prob[4] = c.category_prob[9] = c.category_prob[1] = 0.05f;  // 0.15: not
  c.category_prob[20] = 0.35f;
  p.reset(2);
  EXPECT_NE(p.decide(a, s.grid, {c}, s.sound, nullptr).move, Move::Found);
  // Sure labels (no distribution) are one-hot.
  const CandidateObs sure{{3.2, 3.1}, 4, 0.9f, 3};
  EXPECT_EQ(sure.probability(4), 1.0);
  EXPECT_EQ(sure.probability_of({9, 1}), 0.0);
}

TEST(SearchPolicy, GoesToThePredictedPositionThenLooksAround) {
  Scripted s;
  s.sound.position = Eigen::Vector2d(5.0, 3.0);
  SearchPolicy p(s.config);
  p.reset(2);
  const auto d = p.decide({2, 3, 0}, s.grid, {}, s.sound, nullptr);
  EXPECT_EQ(d.move, Move::Forward);
  EXPECT_EQ(d.reason, "to the predicted position");
  const auto there = p.decide({4.6, 3, 0}, s.grid, {}, s.sound, nullptr);
  EXPECT_EQ(there.move, Move::Left);
  EXPECT_EQ(there.reason, "looking around at the predicted position");
}

TEST(SearchPolicy, RanksCandidatesByTheLossMap) {
  Scripted s;
  // Two boxes 2.5 m away on either side; the loss map is low around (3, 5.5), high elsewhere.
  const std::vector<CandidateObs> cands{{{3.0, 0.5}, 4, 0.9f, 3}, {{3.0, 5.5}, 4, 0.9f, 3}};
  LossField loss;
  loss.width = loss.height = 60;
  loss.resolution = 0.1;
  for (int r = 0; r < 60; ++r)
    for (int c = 0; c < 60; ++c) loss.values.push_back(static_cast<float>((Eigen::Vector2d(0.1 * c, 0.1 * r) - Eigen::Vector2d(3.0, 5.5)).norm()));
  loss.prepare();
  EXPECT_LT(loss.percentile_at({3.0, 5.5}), 0.01);
  EXPECT_GT(loss.percentile_at({3.0, 0.5}), 0.5);
  SearchPolicy with(s.config);
  with.reset(2);
  const auto d = with.decide({3, 3, 0}, s.grid, cands, s.sound, &loss);
  ASSERT_TRUE(d.goal);
  EXPECT_NEAR(d.goal->y(), 5.5, 1e-9) << d.reason;
  // Without the loss map the tie goes to the nearer one (here: equal; the first).
  s.config.use_loss_map = false;
  SearchPolicy without(s.config);
  without.reset(2);
  const auto e = without.decide({3, 2.9, 0}, s.grid, cands, s.sound, &loss);
  ASSERT_TRUE(e.goal);
  EXPECT_NEAR(e.goal->y(), 0.5, 1e-9) << e.reason;
}

// A belief on a grid turned by 90 degrees (origin (10, 0), so cell (c, r)
// has its centre at (10 - 0.5 (r + 0.5), 0.5 (c + 0.5))): a tenth in each of
// four cells, 0.6 in one. Masses counted by hand.
TEST(LossField, MassWithinADiscAndBelowACellOnATurnedGrid) {
  LossField f;
  f.width = f.height = 8;
  f.resolution = 0.5;
  f.yaw = M_PI / 2;
  f.origin = {10, 0};
  f.values.assign(64, 0.0f);
  f.probability.assign(64, 0.0f);
  const auto at = [&](int c, int r) -> float& { return f.probability[static_cast<std::size_t>(r * 8 + c)]; };
  at(2, 2) = 0.6f;                                          // centre (8.75, 1.25)
  at(3, 2) = at(2, 3) = at(1, 2) = at(2, 1) = 0.1f;          // its four neighbours, 0.5 m away
  EXPECT_NEAR(f.mass_within({8.75, 1.25}, 0.1), 0.6, 1e-6);  // its own cell only
  EXPECT_NEAR(f.mass_within({8.75, 1.25}, 0.55), 1.0, 1e-6);  // and the four at 0.5 m
  EXPECT_NEAR(f.mass_within({8.75, 1.75}, 0.1), 0.1, 1e-6);   // cell (3, 2)
  EXPECT_NEAR(f.mass_below({8.75, 1.25}), 0.4, 1e-6);         // the peak: all the rest is below it
  EXPECT_NEAR(f.mass_below({8.25, 1.25}), 0.0, 1e-6);         // cell (2, 3), 0.1: only empty cells below
  EXPECT_NEAR(f.mass_below({7.0, 1.25}), 0.0, 1e-6);          // an empty cell, (2, 6)
  EXPECT_EQ(f.mass_below({20.0, 1.25}), 0.0);                 // off the grid
}

TEST(SearchPolicy, ExploresTheFrontierWithNothingToGoOn) {
  Scripted s;
  for (int r = 0; r < s.grid.height; ++r)
    for (int c = 40; c < s.grid.width; ++c) s.grid.cells[s.grid.index(c, r)] = kUnknown;  // unknown beyond x = 4 m
  SearchPolicy p(s.config);
  p.reset(2);
  const auto d = p.decide({1.0, 3.0, 0}, s.grid, {}, SoundBelief{}, nullptr);
  EXPECT_EQ(d.reason, "exploring the frontier");
  ASSERT_TRUE(d.goal);
  EXPECT_NEAR(d.goal->x(), 3.95, 0.11);
}

}  // namespace
}  // namespace daf::agent
