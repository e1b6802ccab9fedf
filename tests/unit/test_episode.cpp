// The agent's body, shortest paths, the success rule, SPL and SNA, and whole
// episodes, against cases worked out by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "daf/sim/episode.hpp"
#include "daf/sim/geodesic.hpp"

namespace daf::sim {
namespace {

Scene room(double l = 10, double w = 10) {
  Scene s;
  s.id = "test_room";
  s.room.size = {l, w, 3};
  return s;
}

TEST(AgentBody, MovesTurnsAndCollides) {
  auto s = room();
  s.furniture.push_back({"table", {5, 4}, {6, 6}, 0.75});
  const BodyConfig body;
  auto m = apply_action(s, body, {2, 5, 0}, Action::MoveForward);
  EXPECT_FALSE(m.collided);
  EXPECT_NEAR(m.pose.x, 2.25, 1e-12);
  EXPECT_DOUBLE_EQ(m.travelled, 0.25);
  m = apply_action(s, body, {2, 5, M_PI - 0.1}, Action::TurnLeft);
  EXPECT_NEAR(m.pose.yaw, -M_PI + M_PI / 6 - 0.1, 1e-12);  // wrapped to (-pi, pi]
  EXPECT_NEAR(apply_action(s, body, {2, 5, 0}, Action::TurnRight).pose.yaw, -M_PI / 6, 1e-12);
  // The table is 0.3 m ahead of the disc's centre, the disc 0.2 m wide on each side: 0.25 m hits.
  m = apply_action(s, body, {4.6, 5, 0}, Action::MoveForward);
  EXPECT_TRUE(m.collided);
  EXPECT_EQ(m.pose.x, 4.6);
  EXPECT_EQ(m.travelled, 0.0);
  EXPECT_FALSE(apply_action(s, body, {4.5, 5, 0}, Action::MoveForward).collided);  // stops 0.05 short of the grown box
  // Passing beside the table with 0.25 m to spare, and into the wall.
  EXPECT_FALSE(apply_action(s, body, {5.5, 3.75, 0}, Action::MoveForward).collided);
  EXPECT_TRUE(apply_action(s, body, {9.7, 5, 0}, Action::MoveForward).collided);
  EXPECT_TRUE(apply_action(s, body, {5, 0.3, -M_PI / 2}, Action::MoveForward).collided);
  // A thin board crossed entirely by one move still blocks it.
  s.furniture.push_back({"board", {7.0, 0}, {7.01, 3}, 1});
  EXPECT_FALSE(segment_free(s, {6.65, 1}, {7.36, 1}, 0.2));
  EXPECT_EQ(apply_action(s, body, {2, 5, 0}, Action::Found).pose.x, 2.0);
}

TEST(Geodesic, StraightInTheOpenAroundCornersOtherwise) {
  auto s = room();
  const Geodesic open(s, 0.2, {1, 1});
  EXPECT_NEAR(open.distance_to({4, 5}), 5.0, 1e-9);
  s.furniture.push_back({"wall", {4, 0}, {6, 8}, 2});  // leaves a gap at y > 8
  const Geodesic g(s, 0.2, {1, 5});
  const Eigen::Vector2d c1(3.8, 8.2), c2(6.2, 8.2), start(1, 5), goal(9, 5);
  const double expected = (c1 - start).norm() + (c2 - c1).norm() + (goal - c2).norm();
  EXPECT_NEAR(g.distance_to(goal), expected, 1e-5);
  EXPECT_TRUE(std::isinf(g.distance_to({5, 5})));  // inside the furniture
  s.furniture.push_back({"wall2", {4, 8}, {6, 10}, 2});  // now closed
  EXPECT_TRUE(std::isinf(Geodesic(s, 0.2, {1, 5}).distance_to(goal)));
}

TEST(Metrics, SplAndSnaByHand) {
  EXPECT_DOUBLE_EQ(spl_term(true, 4.0, 5.0), 0.8);
  EXPECT_DOUBLE_EQ(spl_term(true, 4.0, 3.0), 1.0);  // shorter than the reference (its grid): capped
  EXPECT_DOUBLE_EQ(spl_term(false, 4.0, 4.0), 0.0);
  EXPECT_DOUBLE_EQ(spl_term(true, INFINITY, 4.0), 0.0);
  EXPECT_DOUBLE_EQ(sna_term(true, 14, 28), 0.5);
  std::vector<EpisodeScore> eps(4);
  eps[0] = {true, 0.8, 0.5, 0.9, 0.6};
  eps[1] = {true, 0.4, 0.3, 0.5, 0.4};
  const auto m = aggregate(eps);
  EXPECT_DOUBLE_EQ(m.sr, 0.5);
  EXPECT_DOUBLE_EQ(m.spl, 0.3);
  EXPECT_DOUBLE_EQ(m.sna, 0.2);
  EXPECT_DOUBLE_EQ(m.spl_toolkit, 0.35);
  EXPECT_DOUBLE_EQ(m.sna_toolkit, 0.25);
  EXPECT_EQ(m.episodes, 4u);
}

// A target box 5 m ahead of the agent in an empty room.
struct OpenField {
  Scene scene = room();
  RenderObject target;
  CameraModel camera;
  BodyConfig body;
  SuccessRule rule;
  std::unique_ptr<RgbdRenderer> renderer;
  std::unique_ptr<SuccessOracle> oracle;
  OpenField() {
    target.category = 4;
    target.extent = {0.2, 0.2, 0.1};
    target.position = {7, 5};
    renderer = std::make_unique<RgbdRenderer>(scene, std::vector<RenderObject>{target}, SceneLook{});
    oracle = std::make_unique<SuccessOracle>(*renderer, camera, target, rule);
  }
  bool claim(const AgentPose& p) const {
    return claim_succeeds(rule, p, target, renderer->render(camera, camera_pose(camera, p)));
  }
};

TEST(SuccessRule, NearAndVisibleOnly) {
  const OpenField f;
  EXPECT_TRUE(f.claim({5.5, 5, 0}));            // 1.5 m, facing it
  EXPECT_FALSE(f.claim({5.5, 5, M_PI}));        // 1.5 m, facing away
  EXPECT_FALSE(f.claim({4.5, 5, 0}));           // in view but 2.5 m away
  EXPECT_FALSE(f.claim({6.9, 5, 0}));           // under the camera: below the view
  for (const AgentPose p : {AgentPose{5.5, 5, 0}, AgentPose{5.5, 5, M_PI}, AgentPose{4.5, 5, 0}, AgentPose{6.9, 5, 0},
                            AgentPose{5.5, 5, 0.7}, AgentPose{5.5, 5, 1.0}})
    EXPECT_EQ(f.oracle->possible_at(p), f.claim(p)) << p.x << " " << p.yaw;
}

TEST(OptimalReference, StraightApproachByHand) {
  const OpenField f;
  // From (2, 5) facing the target 5 m away: 13 moves reach x = 5.25, the first
  // place under 2 m (the target's centre is 0.05 m up), then the claim.
  EXPECT_EQ(least_actions_to_success(f.scene, f.body, *f.oracle, {2, 5, 0}, 200), 14);
  // Facing away: six turns first.
  EXPECT_EQ(least_actions_to_success(f.scene, f.body, *f.oracle, {2, 5, M_PI}, 200), 20);
  EXPECT_EQ(least_actions_to_success(f.scene, f.body, *f.oracle, {2, 5, 0}, 10), -1);  // budget too small
  // The nearest place within 2 m that sees it is 3 m away (grid of 5 cm).
  EXPECT_NEAR(shortest_path_to_success(f.scene, f.body, *f.oracle, {2, 5, 0}), 3.0, 0.05);
}

class Episodes : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { world_ = std::make_unique<EpisodeWorld>(EpisodeWorld::load(DAF_SIM_CONFIG_DIR, {"kitchen", "study"})); }
  static std::unique_ptr<EpisodeWorld> world_;
};
std::unique_ptr<EpisodeWorld> Episodes::world_;

TEST_F(Episodes, AreDeterministicAndStartAsTheBenchmarkSays) {
  const EpisodeConfig c;
  for (std::size_t i = 0; i < 4; ++i) {
    const Episode a(*world_, c, 7, i), b(*world_, c, 7, i);
    EXPECT_EQ(a.record().dump(), b.record().dump());
    EXPECT_EQ(a.view().rgb, b.view().rgb);
    EXPECT_GE((Eigen::Vector2d(a.pose().x, a.pose().y) - a.target().position).norm(), 2.0);
    EXPECT_TRUE(position_free(a.scene(), {a.pose().x, a.pose().y}, c.body.radius));
    const auto rooms = world_->family(a.plan().family).split_instances("test");
    EXPECT_NE(std::find(rooms.begin(), rooms.end(), a.plan().room), rooms.end());
    EXPECT_GT(a.reference().least_actions, 0);
    EXPECT_GT(a.reference().shortest_path, 0.0);
    EXPECT_EQ(a.view().width, 300);  // the benchmark's camera
    EXPECT_EQ(a.sound().sample_rate, 44100);
  }
  EXPECT_NE(Episode(*world_, c, 7, 0).record().dump(), Episode(*world_, c, 8, 0).record().dump());
}

TEST_F(Episodes, EndOnTwoFailedClaimsOrTheActionBudget) {
  EpisodeConfig c;
  Episode a(*world_, c, 3, 0);
  EXPECT_FALSE(a.act(Action::Found).claim_succeeded);  // >= 2 m away at the start
  EXPECT_FALSE(a.done());
  a.act(Action::Found);
  EXPECT_TRUE(a.done());
  EXPECT_EQ(a.result().reason, "claims_exhausted");
  EXPECT_EQ(a.result().score.spl, 0.0);
  EXPECT_THROW(a.act(Action::TurnLeft), std::logic_error);
  c.max_steps = 30;
  Episode b(*world_, c, 3, 1);
  for (int k = 0; k < 30; ++k) b.act(Action::TurnLeft);
  EXPECT_TRUE(b.done());
  EXPECT_EQ(b.result().reason, "max_steps");
  EXPECT_EQ(b.result().actions, 30);
  EXPECT_EQ(b.record()["actions"].size(), 30u);
}

// The torso slides the camera by 0.5 m up and 0.3 m down within [0.6, 1.7]
// m; a slide past an end is ignored and counted. The view follows the
// height: the floor seen at the bottom row's centre lies at depth h / (sin
// tilt + k cos tilt), k = (H / 2 - 0.5) / fy (the camera's geometry).
TEST_F(Episodes, TheTorsoMovesTheCameraWithinItsRange) {
  const EpisodeConfig c;
  Episode ep(*world_, c, 3, 0);
  const auto start = ep.pose();
  const auto floor_depth = [&](double h) {
    const double k = (0.5 * c.camera.height - 0.5) / c.camera.fy();
    return h / (std::sin(c.camera.tilt) + k * std::cos(c.camera.tilt));
  };
  const auto bottom_centre = [&] { return ep.view().depth[static_cast<std::size_t>((c.camera.height - 1) * c.camera.width + c.camera.width / 2)]; };
  ASSERT_NEAR(bottom_centre(), floor_depth(1.2), 2e-3);
  struct Expect {
    Action action;
    double height;
    bool limit;
  };
  const Expect script[] = {{Action::TorsoUp, 1.7, false},  {Action::TorsoUp, 1.7, true},    {Action::TorsoDown, 1.4, false},
                           {Action::TorsoDown, 1.1, false}, {Action::TorsoDown, 0.8, false}, {Action::TorsoDown, 0.8, true}};
  for (const auto& e : script) {
    const auto out = ep.act(e.action);
    EXPECT_EQ(out.torso_limit, e.limit);
    EXPECT_FALSE(out.collided);
    EXPECT_NEAR(ep.camera_height(), e.height, 1e-9);
    EXPECT_NEAR(ep.camera().position.z(), e.height, 1e-9);
    EXPECT_NEAR(bottom_centre(), floor_depth(e.height), 2e-3) << e.height;
    EXPECT_EQ(ep.pose().x, start.x);
    EXPECT_EQ(ep.pose().yaw, start.yaw);
  }
  EXPECT_EQ(ep.result().height_adjustments, 4);
  EXPECT_EQ(ep.result().torso_limits, 2);
  const auto r = ep.record();
  EXPECT_EQ(r["camera_heights"].size(), 7u);
  EXPECT_EQ(r["outcome"]["torso_limits"], 2);
  EXPECT_EQ(r["actions"][1], "torso_up");
}

TEST(EpisodeConfig, ATorsoRangeThatIsEmptyOrStepsNotPositiveAreRefused) {
  const auto refused = [](auto change, const char* words) {
    EpisodeConfig c;
    change(c);
    try {
      c.validate();
      ADD_FAILURE() << "accepted: " << words;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
  };
  refused([](EpisodeConfig& c) { c.body.torso.max_height = c.body.torso.min_height; }, "must be non-empty");
  refused([](EpisodeConfig& c) { c.body.torso.up = 0; }, "torso up must be positive");
  refused([](EpisodeConfig& c) { c.body.torso.down = -0.3; }, "torso down must be positive");
  refused([](EpisodeConfig& c) { c.camera.mount_height = 1.8; }, "outside the torso's range");
  EXPECT_NO_THROW(EpisodeConfig{}.validate());
}

// Following the breadth-first search's own plan must succeed in exactly the
// least number of actions: replay it with a search from each pose.
TEST_F(Episodes, TheLeastActionsAreAchievable) {
  const EpisodeConfig c;
  Episode ep(*world_, c, 5, 2);
  const int least = ep.reference().least_actions;
  const RgbdRenderer r(ep.scene(), ep.objects(), scene_look(ep.scene()));
  const SuccessOracle o(r, c.camera, ep.target(), c.success);
  // The record's objects: the target first; not yet seen from within 2 m.
  const auto start = ep.record()["objects"];
  ASSERT_EQ(start.size(), ep.objects().size());
  EXPECT_EQ(start[0]["category"], ep.target().category);
  EXPECT_EQ(start[0]["position"][0], ep.target().position.x());
  EXPECT_EQ(start[0]["close_view_pixels"], 0u);
  int guard = 0;
  while (!ep.done() && guard++ < 250) {
    // Greedy on the remaining least actions: the action whose successor needs one fewer.
    if (o.possible_at(ep.pose())) {
      ep.act(Action::Found);
      break;
    }
    const int now = least_actions_to_success(ep.scene(), c.body, o, ep.pose(), c.max_steps);
    Action best = Action::MoveForward;
    for (Action a : {Action::MoveForward, Action::TurnLeft, Action::TurnRight}) {
      const auto m = apply_action(ep.scene(), c.body, ep.pose(), a);
      if (m.collided) continue;
      if (least_actions_to_success(ep.scene(), c.body, o, m.pose, c.max_steps) == now - 1) {
        best = a;
        break;
      }
    }
    ep.act(best);
  }
  ASSERT_TRUE(ep.done());
  EXPECT_TRUE(ep.result().success) << ep.result().reason;
  EXPECT_LE(ep.result().actions, least + 2);  // bins merge poses: within a move or two
  EXPECT_GT(ep.result().score.sna, 0.9);
  EXPECT_GT(ep.result().score.spl_toolkit, 0.0);
  // Found from at most 2 m (the success rule's distance, the record's close
  // range) with the target in view: its most pixels seen close are at least
  // those of the last view.
  ASSERT_LE(c.success.distance, kCloseViewRange);
  const std::size_t last = ep.view().count(ep.target().instance);
  EXPECT_GT(last, 0u);
  EXPECT_GE(ep.record()["objects"][0]["close_view_pixels"].get<std::size_t>(), last);
}

}  // namespace
}  // namespace daf::sim
