// The sound-perception processes as the agent sees them: a simulated impact
// sound and a pose in, a SoundInference and a LossMap out, from the DAF
// (daf_sound_perception) and the Ceres baseline (daf_inversion) side by
// side; bad audio is dropped with a health error and the process serves on.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <thread>

#include <nlohmann/json.hpp>

#include "daf/frames.hpp"
#include "daf/model/belief_renderer.hpp"
#include "daf/model/inference.hpp"
#include "daf/runtime/node.hpp"
#include "daf/sim/hrtf.hpp"
#include "daf/sim/object_catalog.hpp"
#include "daf/sim/scene.hpp"
#include "daf/sim/trial.hpp"
#include "support/process.hpp"
#include "support/test_domain.hpp"

namespace {

using namespace std::chrono_literals;
const std::string kModel = std::string(DAF_SOURCE_DIR) + "/models/daf";

pid_t spawn(const std::string& exe, const std::vector<std::string>& args) {
  return daf::test::spawn_process(std::string(DAF_BIN_DIR) + "/" + exe, args);
}

void stop(pid_t pid) {
  kill(pid, SIGTERM);
  int status = 0;
  if (!daf::runtime::wait_until([&] { return waitpid(pid, &status, WNOHANG) == pid; }, 15s)) {
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
    ADD_FAILURE() << "pid " << pid << " ignored SIGTERM";
  }
}

struct SimulatedSound {
  daf::sim::Trial trial;
  daf_msgs::BinauralAudio msg;
};

SimulatedSound simulate(std::uint64_t seed) {
  const std::string dir = std::string(DAF_SOURCE_DIR) + "/config/sim";
  const auto family = daf::sim::RoomFamily::load(dir + "/study.yaml");
  const auto catalog = daf::sim::ObjectCatalog::load(dir + "/objects.yaml");
  const auto scene = daf::sim::make_scene(family, 3);
  SimulatedSound s{daf::sim::sample_trial(scene, catalog, seed), {}};
  const daf::sim::Hrtf hrtf;
  const auto sound = daf::sim::render_trial_sound(s.trial, scene, catalog, hrtf);
  s.msg.header().frame_id("agent");
  s.msg.header().episode_id(seed);
  s.msg.sample_rate(static_cast<std::uint32_t>(sound.sample_rate));
  s.msg.channels(2);
  s.msg.samples(sound.interleaved);
  return s;
}

template <class T>
std::optional<T> take_within(daf::runtime::Subscriber<T>& sub, std::chrono::seconds limit) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < deadline)
    if (auto m = sub.take(200ms)) return m;
  return std::nullopt;
}

void expect_consistent(const daf_msgs::SoundInference& inf, const daf_msgs::LossMap& map, const daf_msgs::Pose2D& pose,
                       const std::string& method) {
  EXPECT_EQ(inf.method(), method);
  EXPECT_NEAR(std::accumulate(inf.category_prob().begin(), inf.category_prob().end(), 0.0), 1.0, 1e-4);
  EXPECT_NEAR(std::accumulate(inf.material_prob().begin(), inf.material_prob().end(), 0.0), 1.0, 1e-4);
  // The global estimate is the egocentric one through the agent's pose.
  const auto w = daf::ego_to_world({inf.ego_x(), inf.ego_y()}, {pose.x(), pose.y()}, pose.yaw());
  EXPECT_NEAR(inf.global_x(), w.x(), 1e-4);
  EXPECT_NEAR(inf.global_y(), w.y(), 1e-4);
  // The map: 80 x 80 at 0.2 m, its corner 8 m behind-right of the agent, turned with it.
  EXPECT_EQ(map.info().width(), 80u);
  EXPECT_EQ(map.info().height(), 80u);
  EXPECT_DOUBLE_EQ(map.info().resolution(), 0.2);
  const auto corner = daf::ego_to_world({-8, -8}, {pose.x(), pose.y()}, pose.yaw());
  EXPECT_NEAR(map.info().origin_x(), corner.x(), 1e-9);
  EXPECT_NEAR(map.info().origin_y(), corner.y(), 1e-9);
  EXPECT_DOUBLE_EQ(map.info().origin_yaw(), pose.yaw());
  ASSERT_EQ(map.values().size(), 6400u);
  const float lowest = *std::min_element(map.values().begin(), map.values().end());
  ASSERT_FALSE(map.minima().empty());
  EXPECT_FLOAT_EQ(map.minima()[0].value(), lowest);  // the best minimum is the global one
  for (const auto& m : map.minima()) {
    const auto e = daf::world_to_ego({m.x(), m.y()}, {pose.x(), pose.y()}, pose.yaw());
    EXPECT_LE(std::abs(e.x()), 8.0);
    EXPECT_LE(std::abs(e.y()), 8.0);
  }
  // The belief: a distribution on the same cells, its point on the map.
  ASSERT_EQ(map.probability().size(), 6400u);
  EXPECT_NEAR(std::accumulate(map.probability().begin(), map.probability().end(), 0.0), 1.0, 1e-3);
  EXPECT_GE(*std::min_element(map.probability().begin(), map.probability().end()), 0.0f);
  const auto b = daf::world_to_ego({map.belief_x(), map.belief_y()}, {pose.x(), pose.y()}, pose.yaw());
  EXPECT_LE(std::abs(b.x()), 8.0);
  EXPECT_LE(std::abs(b.y()), 8.0);
}

TEST(SoundPerception, DafAndInversionAnswerASimulatedSoundAndDropBadAudio) {
  const auto options = daf::test::isolated_options();
  const std::vector<std::string> common{"--set", "model=" + kModel, "--set", "health_period=0.2"};
  auto args = [&](std::vector<std::string> extra) {
    extra.insert(extra.end(), common.begin(), common.end());
    return extra;
  };
  const pid_t daf_pid = spawn("daf_sound_perception", args({}));
  const pid_t inv_pid = spawn("daf_inversion", args({"--remap", "inference=inversion/inference", "--remap",
                                                      "loss_map=inversion/loss_map"}));
  daf::runtime::Node node(options);
  auto health = node.make_subscriber<daf_msgs::ComponentHealth>("health", "latched");
  auto inf_daf = node.make_subscriber<daf_msgs::SoundInference>("inference", "latched");
  auto map_daf = node.make_subscriber<daf_msgs::LossMap>("loss_map", "latched");
  auto inf_inv = node.make_subscriber<daf_msgs::SoundInference>("inversion/inference", "latched");
  auto map_inv = node.make_subscriber<daf_msgs::LossMap>("inversion/loss_map", "latched");
  auto audio = node.make_publisher<daf_msgs::BinauralAudio>("audio", "latched");
  auto poses = node.make_publisher<daf_msgs::Pose2D>("pose", "latched");
  ASSERT_TRUE(audio->wait_for_subscribers(2, 60s)) << "the two processes did not come up";
  ASSERT_TRUE(poses->wait_for_subscribers(2, 10s));

  const auto sound = simulate(11);
  daf_msgs::Pose2D pose;
  pose.header().frame_id("world");
  pose.header().episode_id(11);  // the sound's episode; seq 0: where it was heard
  pose.x(sound.trial.agent.x);
  pose.y(sound.trial.agent.y);
  pose.yaw(sound.trial.agent.yaw);
  ASSERT_TRUE(poses->publish(pose));

  // Bad: mono. Both drop it, say why, and keep serving.
  auto mono = sound.msg;
  mono.channels(1);
  ASSERT_TRUE(audio->publish(mono));
  std::set<std::string> complained;
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while (complained.size() < 2 && std::chrono::steady_clock::now() < deadline) {
    auto h = health->take(500ms);
    if (h && h->errors() > 0) {
      EXPECT_NE(h->last_error().find("needs 2 channels"), std::string::npos) << h->last_error();
      complained.insert(h->name());
    }
  }
  EXPECT_EQ(complained, (std::set<std::string>{"sound_perception", "inversion"}));
  EXPECT_EQ(kill(daf_pid, 0), 0);
  EXPECT_EQ(kill(inv_pid, 0), 0);

  // Good: the simulated sound.
  ASSERT_TRUE(audio->publish(sound.msg));
  const auto a = take_within(*inf_daf, 30s);
  const auto am = take_within(*map_daf, 30s);
  const auto b = take_within(*inf_inv, 60s);
  const auto bm = take_within(*map_inv, 60s);
  ASSERT_TRUE(a && am) << "no DAF output";
  ASSERT_TRUE(b && bm) << "no inversion output";
  expect_consistent(*a, *am, pose, "daf");
  expect_consistent(*b, *bm, pose, "gradient_inversion");
  EXPECT_EQ(a->header().episode_id(), 11u);

  // The process computes what the library computes on the same clip.
  daf::model::configure_torch(1);
  auto model = daf::model::DafModel::load(kModel);
  const daf::audio::Audio clip{44100, 2, sound.msg.samples()};
  const auto direct = daf::model::infer(model, daf::model::make_sound_input(clip, model.config.input));
  EXPECT_NEAR(a->ego_x(), direct.estimate.ego[0], 1e-4);
  EXPECT_NEAR(a->ego_y(), direct.estimate.ego[1], 1e-4);
  ASSERT_EQ(a->latent_mean().size(), direct.mu.size());
  for (std::size_t k = 0; k < direct.mu.size(); ++k) EXPECT_NEAR(a->latent_mean()[k], direct.mu[k], 1e-4);
  // And the same belief.
  const daf::model::BeliefRenderer beliefs(model);
  const auto input = daf::model::make_sound_input(clip, model.config.input);
  const auto belief = beliefs.render(direct, input.psd, {pose.x(), pose.y(), pose.yaw()});
  ASSERT_EQ(am->probability().size(), belief.probability.size());
  double worst = 0;
  for (std::size_t k = 0; k < belief.probability.size(); ++k)
    worst = std::max(worst, std::abs(static_cast<double>(am->probability()[k] - belief.probability[k])));
  EXPECT_LT(worst, 1e-5);
  const auto point = daf::ego_to_world({belief.point[0], belief.point[1]}, {pose.x(), pose.y()}, pose.yaw());
  EXPECT_NEAR(am->belief_x(), point.x(), 1e-3);
  EXPECT_NEAR(am->belief_y(), point.y(), 1e-3);

  inf_daf.reset();
  map_daf.reset();
  inf_inv.reset();
  map_inv.reset();
  health.reset();
  stop(daf_pid);
  stop(inv_pid);
}

// A DAF without its belief's calibration cannot publish the belief beside
// its loss map: it refuses to start, naming the file and what is missing.
TEST(SoundPerception, ADafWithoutItsBeliefCalibrationIsRefusedByName) {
  namespace fs = std::filesystem;
  const auto dir = fs::temp_directory_path() / ("daf_uncalibrated_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::copy(kModel, dir);
  {
    std::ifstream in(dir / "manifest.json");
    auto j = nlohmann::json::parse(in);
    j.erase("belief");
    std::ofstream(dir / "manifest.json") << j.dump();
  }
  const auto r = daf::test::run_process({std::string(DAF_BIN_DIR) + "/daf_sound_perception", "--set", "model=" + dir.string()}, 60);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("manifest.json: no belief calibration"), std::string::npos) << r.output;
  fs::remove_all(dir);
}

// One sound_perception process waiting 60 s for a missing pose, with the
// test's readers of its health and inferences and a writer of sounds.
struct OnePerception {
  explicit OnePerception(const daf::runtime::NodeOptions& options)
      : pid(spawn("daf_sound_perception", {"--set", "model=" + kModel, "--set", "health_period=0.2", "--set", "pose_wait=60"})),
        node(options),
        health(node.make_subscriber<daf_msgs::ComponentHealth>("health", "latched")),
        inference(node.make_subscriber<daf_msgs::SoundInference>("inference", "latched")),
        audio(node.make_publisher<daf_msgs::BinauralAudio>("audio", "latched")) {}
  ~OnePerception() {
    inference.reset();
    health.reset();
    stop(pid);
  }
  // Whether a health report within `limit` names `error`.
  bool reports(const std::string& error, std::chrono::seconds limit) {
    for (const auto until = std::chrono::steady_clock::now() + limit; std::chrono::steady_clock::now() < until;) {
      auto h = health->take(500ms);
      if (h && h->last_error().find(error) != std::string::npos) return true;
    }
    return false;
  }
  pid_t pid;
  daf::runtime::Node node;
  std::unique_ptr<daf::runtime::Subscriber<daf_msgs::ComponentHealth>> health;
  std::unique_ptr<daf::runtime::Subscriber<daf_msgs::SoundInference>> inference;
  std::unique_ptr<daf::runtime::Publisher<daf_msgs::BinauralAudio>> audio;
};

// A sound whose step-0 pose never comes must not hold up the next episode:
// once that episode starts, the old sound is dropped (and said so) at once,
// not after pose_wait, and the new one is answered at its own pose.
TEST(SoundPerception, ANewEpisodeIsNotHeldUpBehindASoundWaitingForItsPose) {
  OnePerception p(daf::test::isolated_options());
  auto& audio = p.audio;
  auto& inference = p.inference;
  auto starts = p.node.make_publisher<daf_msgs::EpisodeStart>("episode_start", "latched");
  auto poses = p.node.make_publisher<daf_msgs::Pose2D>("pose", "latched");
  ASSERT_TRUE(audio->wait_for_subscribers(1, 60s)) << "sound_perception did not come up";
  ASSERT_TRUE(starts->wait_for_subscribers(1, 10s));
  ASSERT_TRUE(poses->wait_for_subscribers(1, 10s));
  auto start = [&](std::uint64_t id) {
    daf_msgs::EpisodeStart s;
    s.header().frame_id("world");
    s.header().episode_id(id);
    s.scene_id("study_3");
    s.room_family("study");
    s.max_steps(200);
    s.max_found_claims(2);
    ASSERT_TRUE(starts->publish(s));
  };

  // Episode 1: its sound, and no pose at all.
  auto first = simulate(1);
  start(1);
  ASSERT_TRUE(audio->publish(first.msg));
  std::this_thread::sleep_for(500ms);  // the sound is being handled: waiting for its pose

  // Episode 2: start, pose, sound. Answered well before the 60 s pose wait.
  const auto second = simulate(2);
  start(2);
  daf_msgs::Pose2D pose;
  pose.header().frame_id("world");
  pose.header().episode_id(2);
  pose.x(second.trial.agent.x);
  pose.y(second.trial.agent.y);
  pose.yaw(second.trial.agent.yaw);
  ASSERT_TRUE(poses->publish(pose));
  ASSERT_TRUE(audio->publish(second.msg));
  std::optional<daf_msgs::SoundInference> answer;
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  while (!answer && std::chrono::steady_clock::now() < deadline) {
    auto m = inference->take(200ms);
    if (m && m->header().episode_id() == 2) answer = m;
    ASSERT_FALSE(m && m->header().episode_id() == 1) << "episode 1's sound was answered without its pose";
  }
  ASSERT_TRUE(answer) << "no inference for episode 2 within 30 s (pose_wait is 60 s)";
  const auto w = daf::ego_to_world({answer->ego_x(), answer->ego_y()}, {pose.x(), pose.y()}, pose.yaw());
  EXPECT_NEAR(answer->global_x(), w.x(), 1e-4);
  EXPECT_NEAR(answer->global_y(), w.y(), 1e-4);

  EXPECT_TRUE(p.reports("episode 1: another episode started before its pose came", 10s))
      << "no health error for episode 1's dropped sound";
}

// A sound that carries its listener pose is placed there, with no pose topic
// at all; a listener pose that is not finite is refused as a bad message.
TEST(SoundPerception, ASoundThatCarriesItsListenerPoseIsPlacedThereWithoutAPoseTopic) {
  OnePerception p(daf::test::isolated_options());
  auto& audio = p.audio;
  ASSERT_TRUE(audio->wait_for_subscribers(1, 60s)) << "sound_perception did not come up";

  auto bad = simulate(5).msg;
  bad.listener_valid(true);
  bad.listener_x(std::nan(""));
  ASSERT_TRUE(audio->publish(bad));
  EXPECT_TRUE(p.reports("the listener pose is not finite", 20s)) << "no health error for a non-finite listener pose";

  auto sound = simulate(7);
  sound.msg.listener_valid(true);
  sound.msg.listener_x(sound.trial.agent.x);
  sound.msg.listener_y(sound.trial.agent.y);
  sound.msg.listener_yaw(sound.trial.agent.yaw);
  ASSERT_TRUE(audio->publish(sound.msg));
  const auto answer = take_within(*p.inference, 30s);  // pose_wait is 60 s: no waiting for a pose
  ASSERT_TRUE(answer) << "no inference within 30 s for a sound that carries its pose";
  const auto w = daf::ego_to_world({answer->ego_x(), answer->ego_y()}, {sound.trial.agent.x, sound.trial.agent.y},
                                   sound.trial.agent.yaw);
  EXPECT_NEAR(answer->global_x(), w.x(), 1e-4);
  EXPECT_NEAR(answer->global_y(), w.y(), 1e-4);
}

}  // namespace
