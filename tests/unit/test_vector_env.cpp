// The vector environment against the single Episode it is made of: the same
// episodes, views, sounds and rewards for the same actions, whatever the
// number of environments and threads; Find Fallen's reward worked out by
// hand; the worker pool's runs; bad input refused before anything steps.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <mutex>
#include <cmath>
#include <random>

#include "daf/config/config.hpp"
#include "daf/sim/episode_config.hpp"
#include "daf/sim/find_fallen_reward.hpp"
#include "daf/sim/vector_env.hpp"
#include "daf/sim/worker_pool.hpp"

namespace daf::sim {
namespace {

TEST(WorkerPool, RunsEveryIndexOnceAndRethrowsTheFirstFailure) {
  WorkerPool pool(3);
  for (int round = 0; round < 50; ++round) {
    std::vector<std::atomic<int>> hits(37);
    pool.run(hits.size(), [&](std::size_t i) { ++hits[i]; });
    for (auto& h : hits) ASSERT_EQ(h.load(), 1);
  }
  std::atomic<int> ran{0};
  EXPECT_THROW(pool.run(10, [&](std::size_t i) {
    ++ran;
    if (i == 4) throw std::runtime_error("task 4");
  }), std::runtime_error);
  EXPECT_EQ(ran.load(), 10);  // the others still ran
  pool.run(0, [](std::size_t) { FAIL(); });
  EXPECT_THROW(WorkerPool(0), std::invalid_argument);
}

RenderObject target_at(double x, double y) {
  RenderObject t;
  t.extent = {0.2, 0.2, 0.2};
  t.position = {x, y};
  return t;
}

TEST(FindFallenReward, TheBenchmarksTermsByHand) {
  const RewardConfig c;  // -0.01 a step, +10 success, +-1 approach past 1 cm
  const auto t = target_at(3, 0);
  EXPECT_DOUBLE_EQ(find_fallen_reward(c, {0, 0, 0}, {0.25, 0, 0}, t, false), -0.01 + 1);   // closer
  EXPECT_DOUBLE_EQ(find_fallen_reward(c, {0.25, 0, 0}, {0, 0, 0}, t, false), -0.01 - 1);   // farther
  EXPECT_DOUBLE_EQ(find_fallen_reward(c, {0, 0, 0}, {0, 0, 0.5}, t, false), -0.01);        // a turn
  EXPECT_DOUBLE_EQ(find_fallen_reward(c, {0, 0, 0}, {0.009, 0, 0}, t, false), -0.01);      // under 1 cm
  EXPECT_DOUBLE_EQ(find_fallen_reward(c, {0, 0, 0}, {0, 0, 0}, t, true), -0.01 + 10);      // a successful claim
  EXPECT_DOUBLE_EQ(find_fallen_reward(c, {0, -1, 0}, {0, 1, 0}, t, false), -0.01);         // as far after as before
  RewardConfig other{0.5, 3, 2, 0.1};
  EXPECT_DOUBLE_EQ(find_fallen_reward(other, {0, 0, 0}, {0.25, 0, 0}, t, false), -0.5 + 2);
  EXPECT_THROW((RewardConfig{-1, 10, 1, 0.01}.validate()), std::invalid_argument);
  EXPECT_THROW((RewardConfig{0.01, NAN, 1, 0.01}.validate()), std::invalid_argument);
}

class VectorEnvs : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { world_ = std::make_unique<EpisodeWorld>(EpisodeWorld::load(DAF_SIM_CONFIG_DIR, {"kitchen", "study"})); }
  static VectorEnvConfig config(std::size_t n, int threads, int side = 64) {
    VectorEnvConfig c;
    c.envs = n;
    c.threads = threads;
    c.labels = true;
    c.episode.camera.width = c.episode.camera.height = side;
    return c;
  }
  static std::unique_ptr<EpisodeWorld> world_;
};
std::unique_ptr<EpisodeWorld> VectorEnvs::world_;

// Actions of environment k at step t: a fixed pseudo-random stream of its own.
std::int64_t action_of(std::size_t k, int t) {
  std::mt19937_64 rng(1000 * k + static_cast<std::uint64_t>(t));
  return static_cast<std::int64_t>(rng() % 4);
}

TEST_F(VectorEnvs, PlayTheSingleEpisodesOfTheirDerivedSeeds) {
  auto c = config(3, 2);
  VectorEnv env(*world_, c);
  env.reset(5);
  const std::size_t px = 64 * 64;
  std::vector<std::unique_ptr<Episode>> single;
  std::vector<std::size_t> index(3, 0);
  for (std::size_t k = 0; k < 3; ++k) single.push_back(std::make_unique<Episode>(*world_, c.episode, vector_env_seed(5, k), 0));
  int resets = 0;
  for (int t = 0; t < 40; ++t) {
    std::vector<std::int64_t> a;
    for (std::size_t k = 0; k < 3; ++k) a.push_back(action_of(k, t));
    env.step(a.data(), a.size());
    const auto& b = env.buffers();
    for (std::size_t k = 0; k < 3; ++k) {
      Episode& s = *single[k];
      const auto out = s.act(static_cast<Action>(a[k]));
      ASSERT_FLOAT_EQ(b.reward[k], static_cast<float>(out.reward)) << "env " << k << " step " << t;
      ASSERT_EQ(b.terminated[k], out.terminated);
      ASSERT_EQ(b.truncated[k], out.truncated);
      ASSERT_EQ(b.reset_mask[k], s.done());
      if (s.done()) {
        ++resets;
        EXPECT_EQ(env.final_of(k).episode_id, s.plan().episode_id);
        EXPECT_EQ(env.final_of(k).result.success, s.result().success);
        EXPECT_EQ(env.final_of(k).rgb, s.view().rgb);
        s.reset(vector_env_seed(5, k), ++index[k]);
        ASSERT_EQ(b.audio_frames[k] * 2u, s.sound().interleaved.size());
        EXPECT_TRUE(std::equal(s.sound().interleaved.begin(), s.sound().interleaved.end(), b.audio.begin() + static_cast<long>(2 * k * c.max_audio_frames)));
      }
      ASSERT_EQ(b.episode_id[k], s.plan().episode_id);
      ASSERT_TRUE(std::equal(s.view().rgb.begin(), s.view().rgb.end(), b.rgb.begin() + static_cast<long>(3 * k * px))) << "env " << k << " step " << t;
      ASSERT_TRUE(std::equal(s.view().depth.begin(), s.view().depth.end(), b.depth.begin() + static_cast<long>(k * px)));
      ASSERT_TRUE(std::equal(s.view().instance.begin(), s.view().instance.end(), b.instance.begin() + static_cast<long>(k * px)));
      ASSERT_EQ(b.pose[3 * k], s.pose().x);
      ASSERT_EQ(b.pose[3 * k + 2], s.pose().yaw);
      ASSERT_EQ(b.episode_step[k], s.step());
      ASSERT_FLOAT_EQ(b.camera_height[k], static_cast<float>(c.episode.camera.mount_height));
    }
  }
  EXPECT_GE(resets, 6);  // a found in four actions: two claims end an episode in about eight
}

TEST_F(VectorEnvs, GiveTheSameBytesWhateverTheirNumberAndThreads) {
  std::vector<std::vector<std::uint8_t>> rgb_of_env0;
  std::vector<std::vector<float>> rewards_of_env0;
  for (const auto& [n, threads] : {std::pair<std::size_t, int>{1, 1}, {4, 1}, {4, 2}, {5, 3}}) {
    VectorEnv env(*world_, config(n, threads));
    env.reset(11);
    std::vector<std::uint8_t> rgb;
    std::vector<float> rewards;
    for (int t = 0; t < 30; ++t) {
      std::vector<std::int64_t> a;
      for (std::size_t k = 0; k < n; ++k) a.push_back(action_of(k, t));
      env.step(a.data(), a.size());
      const auto& b = env.buffers();
      rgb.insert(rgb.end(), b.rgb.begin(), b.rgb.begin() + 64 * 64 * 3);
      rewards.push_back(b.reward[0]);
    }
    rgb_of_env0.push_back(rgb);
    rewards_of_env0.push_back(rewards);
  }
  for (std::size_t i = 1; i < rgb_of_env0.size(); ++i) {
    EXPECT_EQ(rgb_of_env0[i], rgb_of_env0[0]) << "run " << i;
    EXPECT_EQ(rewards_of_env0[i], rewards_of_env0[0]) << "run " << i;
  }
}

// The per-episode hook sees every episode start once, at its first step,
// and its exception reaches the caller.
TEST_F(VectorEnvs, CallTheEpisodeStartHookOncePerEpisode) {
  auto c = config(3, 2);
  std::mutex m;
  std::vector<std::pair<std::size_t, std::uint64_t>> starts;
  c.on_episode_start = [&](std::size_t k, const Episode& e) {
    EXPECT_EQ(e.step(), 0);
    std::lock_guard<std::mutex> lock(m);
    starts.emplace_back(k, e.plan().episode_id);
  };
  VectorEnv env(*world_, c);
  env.reset(2);
  std::size_t expected = 3;
  for (int t = 0; t < 25; ++t) {
    std::vector<std::int64_t> a;
    for (std::size_t k = 0; k < 3; ++k) a.push_back(action_of(k, t));
    env.step(a.data(), a.size());
    for (const auto r : env.buffers().reset_mask) expected += r;
  }
  ASSERT_EQ(starts.size(), expected);
  std::sort(starts.begin(), starts.end());
  EXPECT_TRUE(std::adjacent_find(starts.begin(), starts.end()) == starts.end());  // no episode twice
  for (std::size_t k = 0; k < 3; ++k) {
    const auto last = std::find_if(starts.rbegin(), starts.rend(), [&](const auto& s) { return s.first == k; });
    ASSERT_NE(last, starts.rend());
    EXPECT_EQ(last->second, env.episode(k).plan().episode_id);
  }
  auto failing = config(2, 2);
  failing.on_episode_start = [](std::size_t k, const Episode&) {
    if (k == 1) throw std::runtime_error("hook failed");
  };
  VectorEnv bad(*world_, failing);
  EXPECT_THROW(bad.reset(1), std::runtime_error);
}

// The flat path changes the colours alone: the same depth, labels and sound.
TEST_F(VectorEnvs, FlatShadingKeepsDepthAndLabels) {
  EpisodeConfig textured, flat;
  flat.camera.textured = false;
  const Episode a(*world_, textured, 4, 1), b(*world_, flat, 4, 1);
  EXPECT_EQ(a.view().depth, b.view().depth);
  EXPECT_EQ(a.view().category, b.view().category);
  EXPECT_EQ(a.view().instance, b.view().instance);
  EXPECT_NE(a.view().rgb, b.view().rgb);
  EXPECT_EQ(a.sound().interleaved, b.sound().interleaved);
  const auto config = config::Config::parse("camera: {shading: glossy}", "test.yaml");
  EXPECT_THROW(episode_config_from(config), config::ConfigError);
}

TEST_F(VectorEnvs, RefuseBadInputBeforeSteppingAnything) {
  EXPECT_THROW(VectorEnv(*world_, config(0, 1)), std::invalid_argument);
  EXPECT_THROW(VectorEnv(*world_, config(kMaxVectorEnvs + 1, 1)), std::invalid_argument);
  EXPECT_THROW(VectorEnv(*world_, config(2, 1, 100)), std::invalid_argument);
  VectorEnv env(*world_, config(2, 1));
  const std::int64_t ok[2] = {0, 1};
  EXPECT_THROW(env.step(ok, 2), std::logic_error);  // before reset
  env.reset(3);
  const auto before = env.buffers().pose;
  const std::int64_t bad[2] = {0, 7};
  try {
    env.step(bad, 2);
    FAIL() << "action 7 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("action 7 of environment 1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(env.step(ok, 1), std::invalid_argument);
  EXPECT_EQ(env.buffers().pose, before);
  EXPECT_EQ(env.episode(0).step(), 0);
}

}  // namespace
}  // namespace daf::sim
