// The sim_bridge process plays episodes over DDS with a scripted agent in
// this test process: lockstep frames and poses, the latched sound, bad
// actions ignored and counted, a silent agent timed out, the next episode
// started, and everything equal to the library's own episode.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <optional>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "daf/runtime/messages.hpp"
#include "daf/runtime/node.hpp"
#include "daf/runtime/publisher.hpp"
#include "daf/runtime/subscriber.hpp"
#include "daf/sim/episode.hpp"
#include "support/process.hpp"
#include "support/test_domain.hpp"

namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

pid_t spawn(const std::string& exe, const std::vector<std::string>& args) {
  return daf::test::spawn_process(std::string(DAF_BIN_DIR) + "/" + exe, args);
}

int wait_exit(pid_t pid, std::chrono::seconds timeout) {
  int status = 0;
  if (!daf::runtime::wait_until([&] { return waitpid(pid, &status, WNOHANG) == pid; }, timeout)) {
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
    return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

template <class T>
std::optional<T> take_matching(daf::runtime::Subscriber<T>& sub, std::uint64_t episode, std::uint32_t seq,
                               std::chrono::seconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    auto m = sub.take(200ms);
    if (m && m->header().episode_id() == episode && m->header().seq() == seq) return m;
  }
  return std::nullopt;
}

daf_msgs::AgentAction action(std::uint64_t episode, std::uint32_t step, daf_msgs::ActionType a) {
  daf_msgs::AgentAction m;
  m.header().episode_id(episode);
  m.header().frame_id("agent");
  m.step(step);
  m.action(a);
  return m;
}

TEST(SimBridge, PlaysLockstepEpisodesWithAScriptedAgent) {
  const auto options = daf::test::isolated_options();
  const auto records = fs::temp_directory_path() / ("sim_bridge_" + std::to_string(getpid()) + ".jsonl");
  fs::remove(records);
  const std::uint64_t seed = 4;
  const pid_t sim = spawn("daf_sim_bridge", {"--config", std::string(DAF_SOURCE_DIR) + "/config/sim/serve.yaml", "--set",
                                             "episodes=3", "--set", "seed=" + std::to_string(seed), "--set", "step_timeout=3",
                                             "--set", "start_timeout=3", "--set", "records=" + records.string()});
  daf::runtime::Node node(options);
  auto starts = node.make_subscriber<daf_msgs::EpisodeStart>("episode_start", "latched");
  auto rgbd = node.make_subscriber<daf_msgs::RgbdFrame>("rgbd", "latched");
  auto poses = node.make_subscriber<daf_msgs::Pose2D>("pose", "latched");
  auto audio = node.make_subscriber<daf_msgs::BinauralAudio>("audio", "latched");
  auto status = node.make_subscriber<daf_msgs::EpisodeStatus>("episode_status", "command");
  auto actions = node.make_publisher<daf_msgs::AgentAction>("action", "command");
  ASSERT_TRUE(actions->wait_for_subscribers(1, 30s)) << "sim_bridge did not come up";

  // The library plays the same episode beside us.
  const auto world = daf::sim::EpisodeWorld::load(std::string(DAF_SOURCE_DIR) + "/config/sim", {"kitchen", "study"});
  daf::sim::Episode twin(world, daf::sim::EpisodeConfig{}, seed, 0);
  const auto id = twin.plan().episode_id;

  const auto start = take_matching(*starts, id, 0, 30s);
  ASSERT_TRUE(start);
  EXPECT_EQ(start->scene_id(), twin.scene().id);
  EXPECT_EQ(start->max_steps(), 200u);
  const auto sound = take_matching(*audio, id, 0, 10s);
  ASSERT_TRUE(sound);
  EXPECT_EQ(sound->channels(), 2);
  EXPECT_EQ(sound->samples(), twin.sound().interleaved);
  // It carries where it was heard: the step-0 pose.
  EXPECT_TRUE(sound->listener_valid());
  EXPECT_DOUBLE_EQ(sound->listener_x(), twin.pose().x);
  EXPECT_DOUBLE_EQ(sound->listener_y(), twin.pose().y);
  EXPECT_DOUBLE_EQ(sound->listener_yaw(), twin.pose().yaw);

  using A = daf_msgs::ActionType;
  // The torso's slides among the moves: the frames say the camera's height.
  const std::vector<A> script{daf_msgs::TURN_LEFT, daf_msgs::MOVE_FORWARD, daf_msgs::TORSO_DOWN, daf_msgs::MOVE_FORWARD,
                              daf_msgs::TURN_RIGHT, daf_msgs::TORSO_UP, daf_msgs::MOVE_FORWARD, daf_msgs::FOUND, daf_msgs::FOUND};
  for (std::uint32_t k = 0; k < script.size(); ++k) {
    const auto frame = take_matching(*rgbd, id, k, 10s);
    const auto pose = take_matching(*poses, id, k, 10s);
    ASSERT_TRUE(frame && pose) << "no frame or pose for step " << k;
    EXPECT_EQ(frame->width(), 300u);  // the benchmark's camera
    EXPECT_EQ(frame->rgb(), twin.view().rgb) << "step " << k;
    EXPECT_DOUBLE_EQ(frame->camera_pose().z(), twin.camera_height()) << "step " << k;
    EXPECT_EQ(frame->depth(), twin.view().depth);
    EXPECT_EQ(frame->instance(), twin.view().instance);
    EXPECT_DOUBLE_EQ(pose->x(), twin.pose().x);
    EXPECT_DOUBLE_EQ(pose->yaw(), twin.pose().yaw);
    if (k == 2) {
      ASSERT_TRUE(actions->publish(action(id + 999, k, script[k])));  // a foreign episode
    }
    if (k == 3) {
      ASSERT_TRUE(actions->publish(action(id, k - 1, script[k - 1])));  // a duplicate of the last answer
    }
    if (k == 4) {
      ASSERT_TRUE(actions->publish(action(id, k, static_cast<daf_msgs::ActionType>(7))));  // no such action
    }
    ASSERT_TRUE(actions->publish(action(id, k, script[k])));
    twin.act(static_cast<daf::sim::Action>(static_cast<int>(script[k])));
    if (twin.done()) break;
  }
  const auto end = take_matching(*status, id, static_cast<std::uint32_t>(twin.result().actions), 20s);
  ASSERT_TRUE(end);
  EXPECT_TRUE(end->done());
  EXPECT_EQ(end->success(), twin.result().success);
  EXPECT_EQ(end->reason(), twin.result().reason);
  EXPECT_EQ(end->steps(), static_cast<std::uint32_t>(twin.result().actions));
  EXPECT_DOUBLE_EQ(end->metrics().spl(), twin.result().score.spl);
  EXPECT_DOUBLE_EQ(end->metrics().shortest_path(), twin.result().shortest_path);
  EXPECT_EQ(end->metrics().min_actions(), static_cast<std::uint32_t>(twin.reference().least_actions));
  EXPECT_DOUBLE_EQ(end->metrics().path_length(), twin.result().path_length);

  // Episode 1: the agent stays silent. It times out as a failure...
  daf::sim::Episode second(world, daf::sim::EpisodeConfig{}, seed, 1);
  const auto timed_out = take_matching(*status, second.plan().episode_id, 0, 20s);
  ASSERT_TRUE(timed_out);
  EXPECT_FALSE(timed_out->success());
  EXPECT_EQ(timed_out->reason().rfind("timeout", 0), 0u) << timed_out->reason();
  // ... and episode 2 starts; two claims end it, and the process exits.
  const std::uint64_t third = daf::sim::plan_episode({}, world, seed, 2).episode_id;
  ASSERT_TRUE(take_matching(*rgbd, third, 0, 30s));
  ASSERT_TRUE(actions->publish(action(third, 0, daf_msgs::FOUND)));
  ASSERT_TRUE(take_matching(*rgbd, third, 1, 10s));
  ASSERT_TRUE(actions->publish(action(third, 1, daf_msgs::FOUND)));
  const auto last = take_matching(*status, third, 2, 10s);
  ASSERT_TRUE(last);
  EXPECT_EQ(last->reason(), "claims_exhausted");
  EXPECT_EQ(wait_exit(sim, 30s), 0);

  // The records: one line per episode, the ignored actions counted.
  std::ifstream in(records);
  std::vector<nlohmann::json> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0]["ignored_actions"]["stale_episode"], 1);
  EXPECT_EQ(lines[0]["ignored_actions"]["duplicate"], 1);
  EXPECT_EQ(lines[0]["ignored_actions"]["invalid"], 1);
  EXPECT_EQ(lines[0]["actions"].size(), static_cast<std::size_t>(twin.result().actions));
  EXPECT_EQ(lines[0]["outcome"]["reason"], twin.result().reason);
  EXPECT_EQ(lines[1]["outcome"]["success"], false);
  fs::remove(records);
}

}  // namespace

namespace {

// One episode line per record.
std::vector<nlohmann::json> read_records(const fs::path& file) {
  std::ifstream in(file);
  std::vector<nlohmann::json> out;
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) out.push_back(nlohmann::json::parse(line));
  return out;
}

// The simulator with `records`, 3 episodes of seed 6 and a 30 s wait for an agent.
pid_t start_sim(const fs::path& records, const std::string& log, const std::string& more = "") {
  return daf::test::spawn_process("/bin/sh", {"-c", "exec " + std::string(DAF_BIN_DIR) + "/daf_sim_bridge --config " + DAF_SOURCE_DIR +
                                                        "/config/sim/serve.yaml --set episodes=3 --set seed=6 --set step_timeout=30 "
                                                        "--set start_timeout=30 --set wait_for_agent=30 " + more + " --set records=" +
                                                        records.string() + " >" + log + " 2>&1"});
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

}  // namespace

// A 300 x 300 view with its labels is 900 156 bytes serialized: a 600 000
// byte frame bound refuses it at start, naming both, with the config exit code.
TEST(SimBridge, ACameraWhoseFramesExceedFrameBytesIsRefusedAtStart) {
  (void)daf::test::isolated_options();
  const auto dir = fs::temp_directory_path() / ("sim_frame_bytes_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const auto log = (dir / "log").string();
  const pid_t sim = daf::test::spawn_process(
      "/bin/sh", {"-c", "DAF_FRAME_BYTES=600000 exec " + std::string(DAF_BIN_DIR) + "/daf_sim_bridge --config " + DAF_SOURCE_DIR +
                            "/config/sim/serve.yaml --set labels=true >" + log + " 2>&1"});
  EXPECT_EQ(wait_exit(sim, 60s), 2) << read_text(log);
  EXPECT_NE(read_text(log).find("camera 300 x 300 with labels makes frames of 900156 "), std::string::npos) << read_text(log);
  EXPECT_NE(read_text(log).find("more than frame_bytes 600000"), std::string::npos) << read_text(log);
  fs::remove_all(dir);
}

TEST(SimBridgeStop, SigtermEndsTheWaitForAnAgentWithinOneSecond) {
  (void)daf::test::isolated_options();
  const auto dir = fs::temp_directory_path() / ("sim_stop_wait_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const pid_t sim = start_sim(dir / "r.jsonl", (dir / "log").string());
  std::this_thread::sleep_for(4s);  // loaded, waiting for an agent (30 s)
  const auto t0 = std::chrono::steady_clock::now();
  kill(sim, SIGTERM);  // the shell exec'd the simulator: this is its pid
  const int code = wait_exit(sim, 10s);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(code, 0) << read_text(dir / "log");
  EXPECT_LT(took, 1.0) << "SIGTERM took " << took << " s to end the wait for an agent\n" << read_text(dir / "log");
  fs::remove_all(dir);
}

TEST(SimBridgeStop, SigtermMidEpisodeRecordsItAndTheNextRunGoesOnAfterIt) {
  const auto options = daf::test::isolated_options();
  const auto dir = fs::temp_directory_path() / ("sim_stop_mid_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const auto records = dir / "r.jsonl";
  daf::runtime::Node node(options);
  auto poses = node.make_subscriber<daf_msgs::Pose2D>("pose", "latched");
  auto actions = node.make_publisher<daf_msgs::AgentAction>("action", "command");
  pid_t sim = start_sim(records, (dir / "log1").string());
  // Episode 0 played to its end by two found claims, then two steps of episode 1.
  std::uint64_t first = 0;
  int answered = 0;
  for (const auto deadline = std::chrono::steady_clock::now() + 60s; std::chrono::steady_clock::now() < deadline && answered < 4;) {
    const auto p = poses->take(200ms);
    if (!p) continue;
    if (!first) first = p->header().episode_id();
    const bool second_episode = p->header().episode_id() != first;
    actions->publish(action(p->header().episode_id(), p->header().seq(), second_episode ? daf_msgs::TURN_LEFT : daf_msgs::FOUND));
    answered += second_episode;
  }
  ASSERT_EQ(answered, 4) << read_text(dir / "log1");
  std::this_thread::sleep_for(300ms);
  const auto t0 = std::chrono::steady_clock::now();
  kill(sim, SIGTERM);
  ASSERT_EQ(wait_exit(sim, 10s), 0) << read_text(dir / "log1");
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 1500ms) << read_text(dir / "log1");
  auto recs = read_records(records);
  ASSERT_EQ(recs.size(), 2u) << read_text(dir / "log1");
  EXPECT_EQ(recs[1]["outcome"]["reason"], "shutdown");
  const auto note = nlohmann::json::parse(read_text(records.string() + ".playing"));
  EXPECT_EQ(note["state"], "stopped");
  EXPECT_EQ(note["index"], 1);
  EXPECT_EQ(note["records_bytes"].get<std::uintmax_t>(), fs::file_size(records));

  // The next run goes on with episode 2: nothing recorded twice, nothing skipped.
  sim = start_sim(records, (dir / "log2").string());
  for (const auto deadline = std::chrono::steady_clock::now() + 60s; std::chrono::steady_clock::now() < deadline;) {
    const auto p = poses->take(200ms);
    if (p && p->header().episode_id() != first && p->header().episode_id() != first + 1)
      actions->publish(action(p->header().episode_id(), p->header().seq(), daf_msgs::FOUND));
    if (waitpid(sim, nullptr, WNOHANG) == sim) break;
  }
  recs = read_records(records);
  ASSERT_EQ(recs.size(), 3u) << read_text(dir / "log2");
  EXPECT_EQ(recs[2]["episode_id"].get<std::uint64_t>(), first + 2);
  EXPECT_FALSE(fs::exists(records.string() + ".playing")) << "the note outlived a complete run";
  EXPECT_NE(read_text(dir / "log2").find("stopped after episode 1; going on with episode 2"), std::string::npos) << read_text(dir / "log2");
  fs::remove_all(dir);
}

TEST(SimBridgeStop, ANoteThatDoesNotMatchItsRecordsIsIgnored) {
  (void)daf::test::isolated_options();
  const auto dir = fs::temp_directory_path() / ("sim_stale_note_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const auto records = dir / "r.jsonl";
  // A note of this very run (seed 6, 3 episodes) at episode 1, whose records file was deleted.
  std::ofstream(records.string() + ".playing")
      << R"({"state":"playing","index":1,"episode_id":600002,"seed":6,"episodes":3,"records_bytes":5210,"last_episode_id":600001})";
  const pid_t sim = start_sim(records, (dir / "log").string());
  std::this_thread::sleep_for(4s);
  kill(sim, SIGTERM);
  ASSERT_EQ(wait_exit(sim, 10s), 0) << read_text(dir / "log");
  const auto log = read_text(dir / "log");
  EXPECT_NE(log.find("does not match"), std::string::npos) << log;
  EXPECT_NE(log.find("ignored; starting from episode 0"), std::string::npos) << log;
  EXPECT_EQ(log.find("interrupted by a restart"), std::string::npos) << "a stale note skipped an episode:\n" << log;
  fs::remove_all(dir);
}

// While nothing answers a step, the simulator sends it again every
// repeat_period, with the same episode and seq (a late joiner that missed
// the latched sample gets it live); an answer moves it on.
TEST(SimBridgeStop, AnUnansweredStepIsSentAgain) {
  const auto options = daf::test::isolated_options();
  const auto dir = fs::temp_directory_path() / ("sim_repeat_" + std::to_string(getpid()));
  fs::create_directories(dir);
  daf::runtime::Node node(options);
  auto poses = node.make_subscriber<daf_msgs::Pose2D>("pose", "latched");
  auto frames = node.make_subscriber<daf_msgs::RgbdFrame>("rgbd", "latched");
  auto actions = node.make_publisher<daf_msgs::AgentAction>("action", "command");
  const pid_t sim = start_sim(dir / "r.jsonl", (dir / "log").string(), "--set repeat_period=0.5");
  std::optional<daf_msgs::Pose2D> first;
  for (const auto deadline = std::chrono::steady_clock::now() + 60s; !first && std::chrono::steady_clock::now() < deadline;)
    first = poses->take(200ms);
  ASSERT_TRUE(first) << read_text(dir / "log");
  int repeats = 0, repeated_frames = 0;
  for (const auto until = std::chrono::steady_clock::now() + 3s; std::chrono::steady_clock::now() < until;) {
    if (const auto p = poses->take(50ms)) {
      EXPECT_EQ(p->header().episode_id(), first->header().episode_id());
      EXPECT_EQ(p->header().seq(), 0u);
      EXPECT_EQ(p->x(), first->x());
      ++repeats;
    }
    while (const auto f = frames->take(1ms)) repeated_frames += f->header().seq() == 0;
  }
  EXPECT_GE(repeats, 3) << "3 s of silence at 0.5 s a repeat\n" << read_text(dir / "log");
  EXPECT_GE(repeated_frames, 3);
  actions->publish(action(first->header().episode_id(), 0, daf_msgs::TURN_LEFT));
  std::optional<daf_msgs::Pose2D> next;
  for (const auto deadline = std::chrono::steady_clock::now() + 10s; std::chrono::steady_clock::now() < deadline;)
    if (const auto p = poses->take(200ms); p && p->header().seq() == 1) {
      next = p;
      break;
    }
  EXPECT_TRUE(next) << "the answer did not move it on\n" << read_text(dir / "log");
  kill(sim, SIGTERM);
  EXPECT_EQ(wait_exit(sim, 10s), 0) << read_text(dir / "log");
  fs::remove_all(dir);
}

