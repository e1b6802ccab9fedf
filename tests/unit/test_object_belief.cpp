// The agent's object belief against values worked out by hand (a uniform
// prior, the Gaussian's closed-form mass in a disc, one view's miss factor,
// line of sight behind a wall, the room's walls), and the belief search's
// decisions on scripted maps.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "daf/agent/object_belief.hpp"
#include "daf/agent/search_policy.hpp"

namespace daf::agent {
namespace {

Grid free_grid(int n = 100) {  // 10 m square of known floor
  Grid g;
  g.width = g.height = n;
  g.resolution = 0.1;
  g.cells.assign(static_cast<std::size_t>(n * n), kFree);
  return g;
}

DetectionModel by_range(std::vector<double> range_max, std::vector<double> p) {
  DetectionModel m;
  m.range_max_m = std::move(range_max);
  m.p_detected = std::move(p);
  return m;
}

DetectionModel constant(double p) { return by_range({1e9}, {p}); }

BeliefOptions options() {
  BeliefOptions o;
  o.floor_mass = 0.1;
  o.view_independence = 0.5;
  return o;
}

double density_ratio(const ObjectBelief& b, const Eigen::Vector2d& p, const Eigen::Vector2d& q) {
  return b.mass_within(p, 0.05) / b.mass_within(q, 0.05);  // one cell each
}

TEST(ObjectBelief, AUniformPriorStaysUniformWithoutViews) {
  ObjectBelief b(options(), constant(0.6));
  const auto g = free_grid();
  b.reset(g, [](const Eigen::Vector2d&) { return 0.0; });
  b.update_posterior(g, {5, 5});
  ASSERT_EQ(b.width(), 50);
  for (double v : b.posterior()) ASSERT_NEAR(v, 1.0 / 2500, 1e-12);
}

TEST(ObjectBelief, AGaussianPriorHoldsItsClosedFormMassInADisc) {
  ObjectBelief b(options(), constant(0.6));
  const auto g = free_grid();
  const double sigma = 0.8;
  const Eigen::Vector2d mu(5, 5);
  b.reset(g, [&](const Eigen::Vector2d& p) { return std::exp(-0.5 * (p - mu).squaredNorm() / (sigma * sigma)); });
  b.update_posterior(g, mu);
  double total = 0;
  for (double v : b.posterior()) total += v;
  EXPECT_NEAR(total, 1.0, 1e-9);
  // 0.9 of the mass is the Gaussian's, 1 - exp(-r^2 / 2 sigma^2) within r;
  // 0.1 is uniform over the 100 m^2 map. Cells of 0.2 m: discretisation
  // error of about a per cent.
  const double r = 1.0;
  const double expected = 0.9 * (1 - std::exp(-r * r / (2 * sigma * sigma))) + 0.1 * M_PI * r * r / 100;
  EXPECT_NEAR(b.mass_within(mu, r), expected, 0.03);
}

TEST(ObjectBelief, AViewLowersTheFloorItSawByTheMissProbability) {
  ObjectBelief b(options(), constant(0.6));
  const auto g = free_grid();
  b.reset(g, [](const Eigen::Vector2d&) { return 0.0; });
  b.observe({5, 5, 0}, g, {});  // facing +x, 90 degrees wide, 5 m
  b.update_posterior(g, {5, 5});
  // In view: times 1 - 0.5 * 0.6 = 0.7 against a cell behind.
  EXPECT_NEAR(density_ratio(b, {7.1, 5.1}, {3.1, 5.1}), 0.7, 1e-9);
  EXPECT_NEAR(density_ratio(b, {7.1, 6.9}, {3.1, 5.1}), 0.7, 1e-9);  // 40 degrees off the heading
  EXPECT_NEAR(density_ratio(b, {5.9, 7.9}, {3.1, 5.1}), 1.0, 1e-9);  // 70 degrees: outside the view
  // A second view of the same place lowers it again.
  b.observe({5, 5, 0}, g, {});
  b.update_posterior(g, {5, 5});
  EXPECT_NEAR(density_ratio(b, {7.1, 5.1}, {3.1, 5.1}), 0.49, 1e-9);
  EXPECT_EQ(b.views(), 2u);
}

TEST(ObjectBelief, NothingBehindAWallUnknownFloorOrACandidateIsLowered) {
  ObjectBelief b(options(), constant(0.6));
  auto g = free_grid();
  for (int r = 40; r < 60; ++r) g.cells[g.index(65, r)] = kOccupied;          // a wall piece at x = 6.5 m, y in [4, 6]
  for (int r = 0; r < 100; ++r) g.cells[g.index(80, r)] = kUnknown;           // floor never seen at x = 8.0 .. 8.1
  for (int r = 0; r < 100; ++r) g.cells[g.index(81, r)] = kUnknown;
  b.reset(g, [](const Eigen::Vector2d&) { return 0.0; });
  b.observe({5, 5, 0}, g, {{6.1, 4.3}});
  b.update_posterior(g, {5, 5});
  const Eigen::Vector2d behind_us(3.1, 5.1);
  EXPECT_NEAR(density_ratio(b, {7.1, 5.1}, behind_us), 1.0, 1e-9);   // behind the wall
  EXPECT_NEAR(density_ratio(b, {8.1, 2.3}, behind_us), 1.0, 1e-9);   // unknown floor (in view, clear of the wall)
  EXPECT_NEAR(density_ratio(b, {6.1, 4.3}, behind_us), 1.0, 1e-9);   // where a candidate is
  EXPECT_NEAR(density_ratio(b, {5.9, 4.9}, behind_us), 0.7, 1e-9);   // open floor in view
}

// A claim that did not end the episode: by the benchmark's rule the target
// was not within 2 m with a pixel in view, so that view's floor within 2 m
// keeps failed_claim_miss (0.1) of its probability, candidates' places too,
// and nothing beyond 2 m or outside the view is touched.
TEST(ObjectBelief, AFailedClaimRemovesTheFloorItsViewSawWithinReach) {
  auto o = options();
  o.failed_claim_miss = 0.1;
  ObjectBelief b(o, constant(0.6));
  const auto g = free_grid();
  b.reset(g, [](const Eigen::Vector2d&) { return 0.0; });
  b.observe_failed_claim({5, 5, 0}, g);
  b.update_posterior(g, {5, 5});
  const Eigen::Vector2d behind_us(3.1, 5.1);
  EXPECT_NEAR(density_ratio(b, {6.5, 5.1}, behind_us), 0.1, 1e-9);  // 1.5 m ahead
  EXPECT_NEAR(density_ratio(b, {6.1, 5.9}, behind_us), 0.1, 1e-9);  // 39 degrees off the heading, 1.4 m
  EXPECT_NEAR(density_ratio(b, {7.3, 5.1}, behind_us), 1.0, 1e-9);  // 2.3 m ahead: beyond the reach
  EXPECT_NEAR(density_ratio(b, {5.5, 6.5}, behind_us), 1.0, 1e-9);  // 72 degrees: outside the view
  EXPECT_EQ(b.views(), 0u);  // not a view: the frame after the claim is observed as one
}

TEST(ObjectBelief, TheRoomRemovesFurnitureAndWhatLiesBeyondItsWalls) {
  BeliefOptions o = options();
  o.occupied_weight = 0.05;
  o.outside_weight = 1e-3;
  ObjectBelief b(o, constant(0.6));
  auto g = free_grid();
  // A closed room x, y in [2, 8] (walls one cell thick), a 1 m table block inside.
  for (int k = 20; k <= 80; ++k) g.cells[g.index(k, 20)] = g.cells[g.index(k, 80)] = g.cells[g.index(20, k)] = g.cells[g.index(80, k)] = kOccupied;
  for (int r = 60; r < 70; ++r)
    for (int c = 60; c < 70; ++c) g.cells[g.index(c, r)] = kOccupied;
  b.reset(g, [](const Eigen::Vector2d&) { return 0.0; });
  b.update_posterior(g, {4, 4});
  const Eigen::Vector2d inside(4.1, 4.1);
  EXPECT_NEAR(density_ratio(b, {6.5, 6.5}, inside), 0.05, 1e-9);  // inside the table
  EXPECT_NEAR(density_ratio(b, {9.1, 9.1}, inside), 1e-3, 1e-12);  // beyond the walls
  EXPECT_NEAR(density_ratio(b, {7.5, 3.1}, inside), 1.0, 1e-9);
  // A wall seen in pieces: a 0.2 m gap still closes the room...
  g.cells[g.index(80, 50)] = g.cells[g.index(80, 51)] = kUnknown;
  b.update_posterior(g, {4, 4});
  EXPECT_NEAR(density_ratio(b, {9.1, 9.1}, inside), 1e-3, 1e-12);
  // ...a 1 m door opens it.
  for (int r = 45; r < 55; ++r) g.cells[g.index(80, r)] = kUnknown;
  b.update_posterior(g, {4, 4});
  EXPECT_NEAR(density_ratio(b, {9.1, 9.1}, inside), 1.0, 1e-9);
}

TEST(DetectionModel, BinsAreReadByRangeAndCheckedForSense) {
  const auto m = by_range({1.0, 2.0, 1e9}, {0.6, 0.5, 0.2});
  EXPECT_EQ(m.at(0.5), 0.6);
  EXPECT_EQ(m.at(1.5), 0.5);
  EXPECT_EQ(m.at(7.0), 0.2);
  EXPECT_THROW(by_range({1.0, 2.0}, {0.5}).check(), std::invalid_argument);
  EXPECT_THROW(by_range({2.0, 1.0}, {0.5, 0.5}).check(), std::invalid_argument);
  EXPECT_THROW(by_range({1.0}, {1.5}).check(), std::invalid_argument);
}

TEST(DetectionModel, ByRangeAndSizeWhereMeasuredElseByRange) {
  DetectionModel m{{1.0, 1e9}, {0.6, 0.2}, {16, 1e18}, {0.1, 0.9, -1, 0.5}};
  m.check();
  EXPECT_EQ(m.at(0.5, 10), 0.1);
  EXPECT_EQ(m.at(0.5, 100), 0.9);
  EXPECT_EQ(m.at(3.0, 10), 0.2);  // not measured: the range's
  EXPECT_EQ(m.at(3.0, 100), 0.5);
  m.p_cell.pop_back();
  EXPECT_THROW(m.check(), std::invalid_argument);
}

// The sound says what the object is, so how visible it is: a view lowers
// the place of a 3 cm object less than that of a 30 cm one.
TEST(BeliefSearch, ASmallTargetsPlaceIsLoweredLessByAView) {
  const auto lowered = [](int category) {
    PolicyConfig c;
    c.belief_search = true;
    c.detection = {{1.0, 3.0, 1e9}, {0.6, 0.5, 0.2}, {16, 1e18}, {0.1, 0.8, 0.1, 0.8, 0.05, 0.4}};
    c.category_size_m.fill(0.1);
    c.category_size_m[4] = 0.30;
    c.category_size_m[20] = 0.03;
    SoundBelief sound;  // no position: a uniform prior
    sound.category_prob[static_cast<std::size_t>(category)] = 1.0f;
    SearchPolicy p(c);
    p.reset(2);
    p.decide({5, 5, 0}, free_grid(), {}, sound, nullptr);
    return density_ratio(*p.belief(), {7.1, 5.1}, {2.9, 4.9});  // 2.1 m in front against 2.1 m behind
  };
  // 0.3 * (0.03 * 128 / 2.15)^2 = 1 pixel: 0.1; 0.3 * (0.3 * 128 / 2.15)^2 = 96 pixels: 0.8.
  const double rho = BeliefOptions{}.view_independence;
  EXPECT_NEAR(lowered(20), 1 - rho * 0.1, 1e-9);
  EXPECT_NEAR(lowered(4), 1 - rho * 0.8, 1e-9);
}

struct BeliefScript {
  PolicyConfig config;
  Grid grid = free_grid();
  SoundBelief sound;
  BeliefScript() {
    config.belief_search = true;
    config.detection = constant(0.6);
    config.sound_sigma = 0.5;
    config.cost.comfort = 0.2;
    sound.category_prob[4] = 0.6f;  // box, cup, bottle
    sound.category_prob[9] = 0.3f;
    sound.category_prob[1] = 0.1f;
  }
};

TEST(BeliefSearch, WalksToTheSoundsPeakAndFacesIt) {
  BeliefScript s;
  s.sound.position = Eigen::Vector2d(8.0, 5.0);
  SearchPolicy p(s.config);
  p.reset(2);
  auto d = p.decide({2, 5, 0}, s.grid, {}, s.sound, nullptr);
  ASSERT_TRUE(d.goal) << d.reason;
  EXPECT_EQ(d.reason, "to a belief peak");
  EXPECT_NEAR((*d.goal - Eigen::Vector2d(8.0, 5.0)).norm(), 0.0, 0.3);
  EXPECT_EQ(d.move, Move::Forward);
  // Near the peak, turned away from it: it turns to face it.
  d = p.decide({7.2, 5.0, M_PI / 2}, s.grid, {}, s.sound, nullptr);
  EXPECT_EQ(d.reason, "facing a belief peak");
  EXPECT_EQ(d.move, Move::Right);
  ASSERT_NE(p.belief(), nullptr);
}

TEST(BeliefSearch, ClaimsByCategoryOrByWhereTheSoundPutsIt) {
  BeliefScript s;
  s.config.claim_by_both = false;  // the OR rule (claim_evidence either): a category alone claims
  s.config.claim_threshold = 0.5;
  s.config.claim_distance = 1.5;  // the candidates below are 1.2 m away
  const AgentState a{2, 5, 0};
  // A box (a target category) in front, far from the sound's peak: claimed by its category.
  s.sound.position = Eigen::Vector2d(8.0, 8.0);
  SearchPolicy p(s.config);
  p.reset(2);
  EXPECT_EQ(p.decide(a, s.grid, {{{3.2, 5.1}, 4, 0.9f, 3}}, s.sound, nullptr).move, Move::Found);
  // A pen (not a target category) there: not claimed.
  p.reset(2);
  EXPECT_NE(p.decide(a, s.grid, {{{3.2, 5.1}, 20, 0.9f, 3}}, s.sound, nullptr).move, Move::Found);
  // The pen where the sound puts the object (over 0.5 of the belief within 1 m): claimed.
  s.sound.position = Eigen::Vector2d(3.3, 5.1);
  p.reset(2);
  EXPECT_EQ(p.decide(a, s.grid, {{{3.2, 5.1}, 20, 0.9f, 3}}, s.sound, nullptr).move, Move::Found);
  // A failed claim is not repeated on the same candidate.
  EXPECT_NE(p.decide(a, s.grid, {{{3.2, 5.1}, 20, 0.9f, 3}}, s.sound, nullptr).move, Move::Found);
}

// P(target category) weighs the view's categories by the sound's: with the
// sound 0.6 box (4), 0.3 (9), 0.1 (1) and the object far from where it puts
// it (the belief's mass within 1 m of the candidates about 0.002), a sure
// category 1 is 0.1 likely, a candidate the view calls box or pen (20) half
// and half 0.6 * 0.5 = 0.3 (hand-computed); by the top 3 alone the first
// would be sure.
TEST(BeliefSearch, TheSoundsCategoryProbabilitiesWeighTheViews) {
  BeliefScript s;
  s.config.claim_by_both = false;  // the OR rule (claim_evidence either): a category alone claims
  s.config.claim_threshold = 0.25;
  s.config.go_threshold = 0.25;
  s.config.claim_distance = 1.5;
  s.sound.position = Eigen::Vector2d(8.0, 8.0);
  const AgentState a{2, 5, 0};
  const CandidateObs third{{3.2, 5.1}, 1, 0.9f, 3};
  CandidateObs mixed{{3.2, 5.1}, 4, 0.9f, 3};
  mixed.category_prob[4] = 0.5f;
  mixed.category_prob[20] = 0.5f;
  SearchPolicy p(s.config);
  p.reset(2);
  EXPECT_NE(p.decide(a, s.grid, {third}, s.sound, nullptr).move, Move::Found);
  p.reset(2);
  EXPECT_EQ(p.decide(a, s.grid, {mixed}, s.sound, nullptr).move, Move::Found);
  s.config.category_by_sound = false;
  SearchPolicy top3(s.config);
  top3.reset(2);
  EXPECT_EQ(top3.decide(a, s.grid, {third}, s.sound, nullptr).move, Move::Found);
  // At a threshold between the two hand-computed values, 0.31: the mixed one is not claimed.
  s.config.category_by_sound = true;
  s.config.claim_threshold = s.config.go_threshold = 0.31;
  SearchPolicy strict(s.config);
  strict.reset(2);
  EXPECT_NE(strict.decide(a, s.grid, {mixed}, s.sound, nullptr).move, Move::Found);
}

// With claim_evidence both, P(target) is Bayes' rule over the two: M L /
// (M L + 1 - M), M the belief's mass within claim_radius, L = C /
// category_chance. A box (C = 0.6: the sound's 0.6 over its 1.0 in all)
// far from where the sound puts the object is claimed by the OR of either
// but not by both; near it, it is, with the probability the formula gives
// on the belief's own mass; a pen there (C = 0) is claimed by either alone.
TEST(BeliefSearch, WithBothTheSoundsPlaceAndTheCategoryMustAgree) {
  BeliefScript s;
  s.config.claim_threshold = s.config.go_threshold = 0.5;
  s.config.claim_distance = 1.5;
  s.config.category_chance = 0.1;
  s.config.view_claim_threshold = 1;  // off: the candidates' claims alone
  const AgentState a{2, 5, 0};
  const CandidateObs box{{3.2, 5.1}, 4, 0.9f, 3}, pen{{3.2, 5.1}, 20, 0.9f, 3};
  const auto decide = [&](bool both, const CandidateObs& c, const Eigen::Vector2d& sound_at) {
    s.config.claim_by_both = both;
    s.sound.position = sound_at;
    auto p = std::make_unique<SearchPolicy>(s.config);
    p->reset(2);
    auto d = p->decide(a, s.grid, {c}, s.sound, nullptr);
    return std::pair{std::move(p), d};
  };
  const Eigen::Vector2d far(8.0, 8.0), near(3.3, 5.1);
  EXPECT_EQ(decide(false, box, far).second.move, Move::Found);
  EXPECT_NE(decide(true, box, far).second.move, Move::Found);
  const auto [policy, d] = decide(true, box, near);
  ASSERT_EQ(d.move, Move::Found) << d.reason;
  ASSERT_TRUE(d.claim);
  const double m = policy->belief()->mass_within(box.position, s.config.claim_radius), l = 0.6 / 0.1;
  EXPECT_GT(m, 0.3);
  EXPECT_EQ(d.claim->kind, "candidate");
  EXPECT_NEAR(d.claim->probability, m * l / (m * l + 1 - m), 1e-9);
  EXPECT_NEAR(d.claim->category, 0.6, 1e-6);
  EXPECT_NEAR(d.claim->mass, m, 1e-12);
  EXPECT_EQ(d.claim->position, box.position);
  EXPECT_EQ(decide(false, pen, near).second.move, Move::Found);
  EXPECT_NE(decide(true, pen, near).second.move, Move::Found);
}

// claim_distance is the claim's reach: a box 1.3 m ahead is claimed with
// the reach at 1.5 m; at 1.2 m the agent walks on towards it instead.
TEST(BeliefSearch, ClaimsOnlyWithinTheClaimDistance) {
  BeliefScript s;
  s.config.claim_by_both = false;  // the OR rule (claim_evidence either): a category alone claims
  s.config.claim_threshold = 0.5;
  s.sound.position = Eigen::Vector2d(8.0, 8.0);
  const AgentState a{2, 5, 0};
  const std::vector<CandidateObs> box{{{3.3, 5.0}, 4, 0.9f, 3}};
  s.config.claim_distance = 1.5;
  SearchPolicy far(s.config);
  far.reset(2);
  EXPECT_EQ(far.decide(a, s.grid, box, s.sound, nullptr).move, Move::Found);
  s.config.claim_distance = 1.2;
  SearchPolicy near(s.config);
  near.reset(2);
  const auto d = near.decide(a, s.grid, box, s.sound, nullptr);
  EXPECT_EQ(d.move, Move::Forward) << d.reason;
  EXPECT_EQ(d.reason, "to a likely candidate");
  // One step on (0.25 m), 1.05 m from it: claimed.
  EXPECT_EQ(near.decide({2.25, 5, 0}, s.grid, box, s.sound, nullptr).move, Move::Found);
}

// A pen in front, unlikely to be the target (not a category the sound
// names, far from where it puts the object): never claimed in an episode
// of 100 actions until its last 20, where the thresholds fall to 0 (at
// the last action any bet is better than none). Without late claims, never.
TEST(BeliefSearch, LateInTheEpisodeAClaimLeftIsSpentOnTheBestBet) {
  const auto first_claim = [](int late) {
    BeliefScript s;
    s.config.late_claim_actions = late;
    s.sound.position = Eigen::Vector2d(8.0, 8.0);
    SearchPolicy p(s.config);
    p.reset(2, 0, 100);
    for (int step = 1; step <= 100; ++step)
      if (p.decide({2, 5, 0}, s.grid, {{{3.2, 5.0}, 20, 0.9f, 3}}, s.sound, nullptr).move == Move::Found) return step;
    return 0;
  };
  const int late = first_claim(20);
  EXPECT_GT(late, 80);
  EXPECT_LE(late, 100);
  EXPECT_EQ(first_claim(0), 0);
}

// In the search: the step after a `found` claim that failed, the floor it
// faced holds a tenth of what it held; with failed_claim_miss 1, as much.
TEST(BeliefSearch, AFailedClaimMovesTheBeliefAway) {
  const auto ratio_after_claim = [](double miss) {
    BeliefScript s;
    s.config.belief.failed_claim_miss = miss;
    s.config.view_claim_threshold = 0.05;
    s.sound.position = Eigen::Vector2d(3.2, 5.0);
    SearchPolicy p(s.config);
    p.reset(2);
    const AgentState a{2, 5, 0};
    EXPECT_EQ(p.decide(a, s.grid, {}, s.sound, nullptr).move, Move::Found);
    const double before = p.belief()->mass_within({3.1, 5.1}, 0.05) / p.belief()->mass_within({0.9, 5.1}, 0.05);
    p.decide(a, s.grid, {}, s.sound, nullptr);
    return p.belief()->mass_within({3.1, 5.1}, 0.05) / p.belief()->mass_within({0.9, 5.1}, 0.05) / before;
  };
  const double view = 1 - BeliefOptions{}.view_independence * 0.6;  // the next view's factor (detection 0.6)
  EXPECT_NEAR(ratio_after_claim(0.1), 0.1 * view, 1e-9);             // and the claim's
  EXPECT_NEAR(ratio_after_claim(1.0), view, 1e-9);
}

// The sound puts the object 1.6 m ahead and 22 degrees to the left: out of
// the view claim's reach of before (0 and 0: the claim distance, 1.2 m, and
// the found angle, 20 degrees), in it at 1.8 m and 40 degrees, not at 15,
// and not through a wall between.
TEST(BeliefSearch, AViewClaimCountsTheMassInItsReachInTheLineOfSight) {
  const auto claims = [](double distance, double angle_deg, bool wall) {
    BeliefScript s;
    s.config.view_claim_threshold = 0.2;
    s.config.view_claim_distance = distance;
    s.config.view_claim_angle = angle_deg * M_PI / 180;
    s.sound.position = Eigen::Vector2d(3.5, 5.6);
    if (wall)
      for (int r = 40; r < 80; ++r) s.grid.cells[s.grid.index(27, r)] = kOccupied;  // x 2.7 to 2.8 m, y 4 to 8 m
    SearchPolicy p(s.config);
    p.reset(2);
    return p.decide({2, 5, 0}, s.grid, {}, s.sound, nullptr).move == Move::Found;
  };
  EXPECT_FALSE(claims(0, 0, false));
  EXPECT_TRUE(claims(1.8, 40, false));
  EXPECT_FALSE(claims(1.8, 40, true));
  EXPECT_FALSE(claims(1.8, 15, false));
}

TEST(BeliefSearch, TheDafsBeliefIsThePriorWhenTheLossMapCarriesIt) {
  BeliefScript s;
  s.sound.position = Eigen::Vector2d(8.0, 8.0);  // the point says one corner...
  LossField loss;  // ...the belief another: all of it in the cell around (8, 2)
  loss.width = loss.height = 50;
  loss.resolution = 0.2;
  loss.values.assign(2500, 1.0f);
  loss.probability.assign(2500, 0.0f);
  loss.probability[static_cast<std::size_t>(10 * 50 + 40)] = 1.0f;
  loss.prepare();
  EXPECT_NEAR(loss.density_at({8.1, 2.1}), 25.0, 1e-6);  // 1 over 0.04 m^2
  SearchPolicy p(s.config);
  p.reset(2);
  const auto d = p.decide({2, 5, 0}, s.grid, {}, s.sound, &loss);
  ASSERT_TRUE(d.goal) << d.reason;
  EXPECT_LT((*d.goal - Eigen::Vector2d(8.1, 2.1)).norm(), 0.8);
  // A variant that does not use the loss map (modular_belief) starts from
  // the Gaussian around the point, though the map is there.
  s.config.use_loss_map = false;
  SearchPolicy q(s.config);
  q.reset(2);
  const auto e = q.decide({2, 5, 0}, s.grid, {}, s.sound, &loss);
  ASSERT_TRUE(e.goal) << e.reason;
  EXPECT_LT((*e.goal - Eigen::Vector2d(8.0, 8.0)).norm(), 0.8);
}

}  // namespace
}  // namespace daf::agent
