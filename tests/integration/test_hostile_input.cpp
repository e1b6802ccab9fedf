// Hostile input: while the whole stack plays an episode, a publisher sends
// malformed and extreme messages to every topic the stack reads: bytes that
// do not decode, sizes that disagree with buffers, huge and negative sizes,
// NaN, stale steps, episodes older than the current one. Each must give a
// ComponentHealth error from every component that reads the topic, no
// process may die, and the episodes must come out exactly as in a clean run
// of the same stack (same actions, same outcome).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <future>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "daf/runtime/node.hpp"
#include "daf/runtime/raw_writer.hpp"
#include "support/process.hpp"
#include "support/stack_yaml.hpp"
#include "support/test_domain.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

const std::string kBin = DAF_BIN_DIR;

std::string stack(const fs::path& records) {
  daf::test::StackYaml s;
  // The cases are sent over the first episodes (measured with the claims by
  // both and late claims: episodes 0 to 6 on an idle machine, 0 to 9 beside
  // the whole suite, where the last case met the end of a 10-episode run):
  // twenty leave the margin. Episodes are short, so the run's length does
  // not follow the agent's success rate (a failed episode plays every
  // action the simulator allows).
  s.episodes = 20;
  s.seed = 11;
  s.max_steps = 80;
  s.records = records.string();
  return stack_yaml(s);
}

struct Launch {
  fs::path dir;
  std::future<daf::test::ProcessResult> process;
};

Launch start_stack(const daf::runtime::NodeOptions& o, const std::string& tag) {
  Launch l;
  l.dir = fs::temp_directory_path() / ("hostile_" + tag + "_" + std::to_string(getpid()));
  fs::remove_all(l.dir);
  fs::create_directories(l.dir);
  std::ofstream(l.dir / "stack.yaml") << stack(l.dir / "episodes.jsonl");
  l.process = std::async(std::launch::async, [o, file = (l.dir / "stack.yaml").string()] {
    return daf::test::run_process(
        {kBin + "/dafctl", "--domain", std::to_string(o.domain_id), "--prefix", o.topic_prefix, "launch", file}, 240);
  });
  return l;
}

std::vector<nlohmann::json> episodes(const fs::path& dir) {
  std::ifstream in(dir / "episodes.jsonl");
  std::vector<nlohmann::json> out;
  for (std::string line; std::getline(in, line);) out.push_back(nlohmann::json::parse(line));
  return out;
}

// Every ComponentHealth error seen, by component.
class HealthLog {
 public:
  explicit HealthLog(daf::runtime::Node& node) : sub_(node.make_subscriber<daf_msgs::ComponentHealth>("health", "command")) {
    sub_->on_message([this](const daf_msgs::ComponentHealth& h) {
      if (h.state() != daf_msgs::ERROR) return;
      std::lock_guard<std::mutex> lock(mutex_);
      errors_.emplace_back(h.name(), h.last_error());
      changed_.notify_all();
    });
  }
  // Whether `component` reported an error containing one of the '|'-separated
  // `texts` (within `timeout`).
  bool wait_for(const std::string& component, const std::string& texts, std::chrono::milliseconds timeout) {
    std::vector<std::string> any;
    for (std::size_t a = 0, b; a <= texts.size(); a = b + 1) {
      b = std::min(texts.find('|', a), texts.size());
      any.push_back(texts.substr(a, b - a));
    }
    std::unique_lock<std::mutex> lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] {
      for (const auto& [name, what] : errors_)
        for (const auto& text : any)
          if (name == component && what.find(text) != std::string::npos) return true;
      return false;
    });
  }
  std::string dump() {
    std::lock_guard<std::mutex> lock(mutex_);
    std::string s;
    for (const auto& [name, what] : errors_) s += "  " + name + ": " + what + "\n";
    return s;
  }

 private:
  std::unique_ptr<daf::runtime::Subscriber<daf_msgs::ComponentHealth>> sub_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<std::pair<std::string, std::string>> errors_;
};

// One hostile message: what it is, how to send it, who must report it and how.
struct Case {
  std::string what;
  std::function<bool()> send;
  std::vector<std::string> readers;
  std::string expect;
};

daf_msgs::MessageHeader header(std::uint64_t episode, std::uint32_t seq) {
  daf_msgs::MessageHeader h;
  h.stamp_ns(1);
  h.frame_id("world");
  h.episode_id(episode);
  h.seq(seq);
  return h;
}

template <class T>
T with_header(std::uint64_t episode, std::uint32_t seq) {
  T m;
  m.header(header(episode, seq));
  return m;
}

daf_msgs::GridInfo grid(std::uint32_t side) {
  daf_msgs::GridInfo g;
  g.resolution(0.1);
  g.width(side);
  g.height(side);
  return g;
}

daf_msgs::SoundInference inference(std::uint64_t episode, std::uint32_t seq) {
  auto m = with_header<daf_msgs::SoundInference>(episode, seq);
  m.method("daf");
  m.category_prob()[0] = 1.0f;
  m.material_prob()[0] = 1.0f;
  return m;
}

const std::vector<std::string> kPoseReaders{"agent", "sound_perception", "modular_predictor"};
const std::vector<std::string> kStartReaders{"agent", "vision_mapper", "sound_perception", "modular_predictor"};
const std::vector<std::string> kAudioReaders{"sound_perception", "modular_predictor"};

TEST(HostileInput, EveryBadMessageIsReportedAndTheEpisodesAreUnharmed) {
  const auto options = daf::test::isolated_options();

  // The clean run: what the episodes must be.
  auto clean = start_stack(options, "clean");
  const auto clean_result = clean.process.get();
  ASSERT_EQ(clean_result.exit_code, 0) << clean_result.output;
  const auto expected = episodes(clean.dir);
  ASSERT_EQ(expected.size(), 20u);

  daf::runtime::Node node(options), raw_node(options);
  HealthLog health(node);
  auto hostile = start_stack(options, "hostile");

  // The episode being played and its step, from the simulator's poses.
  auto pose_in = node.make_subscriber<daf_msgs::Pose2D>("pose", "latched");
  std::pair<std::uint64_t, std::uint32_t> now{0, 0};
  const auto wait_step = [&](std::uint32_t at_least) {
    const auto deadline = std::chrono::steady_clock::now() + 120s;
    while (std::chrono::steady_clock::now() < deadline) {
      if (const auto p = pose_in->take(100ms)) now = {p->header().episode_id(), p->header().seq()};
      if (now.first != 0 && now.second >= at_least) return true;
    }
    return false;
  };
  ASSERT_TRUE(wait_step(2)) << "the episode never reached step 2";

  auto start = node.make_publisher<daf_msgs::EpisodeStart>("episode_start", "latched");
  auto pose = node.make_publisher<daf_msgs::Pose2D>("pose", "latched");
  auto occupancy = node.make_publisher<daf_msgs::OccupancyGrid>("occupancy", "latched");
  auto candidates = node.make_publisher<daf_msgs::ObjectCandidates>("candidates", "latched");
  auto loss = node.make_publisher<daf_msgs::LossMap>("loss_map", "latched");
  auto daf_inf = node.make_publisher<daf_msgs::SoundInference>("inference", "latched");
  auto modular_inf = node.make_publisher<daf_msgs::SoundInference>("modular_inference", "latched");
  auto truth = node.make_publisher<daf_msgs::SoundInference>("truth", "latched");
  auto audio = node.make_publisher<daf_msgs::BinauralAudio>("audio", "latched");
  auto rgbd = node.make_publisher<daf_msgs::RgbdFrame>("rgbd", "latched");
  auto action = node.make_publisher<daf_msgs::AgentAction>("action", "command");
  daf::runtime::RawWriter raw_start(raw_node, "episode_start", "daf_msgs::EpisodeStart", "latched");
  daf::runtime::RawWriter raw_pose(raw_node, "pose", "daf_msgs::Pose2D", "latched");
  daf::runtime::RawWriter raw_occupancy(raw_node, "occupancy", "daf_msgs::OccupancyGrid", "latched");
  daf::runtime::RawWriter raw_candidates(raw_node, "candidates", "daf_msgs::ObjectCandidates", "latched");
  daf::runtime::RawWriter raw_loss(raw_node, "loss_map", "daf_msgs::LossMap", "latched");
  daf::runtime::RawWriter raw_inference(raw_node, "inference", "daf_msgs::SoundInference", "latched");
  daf::runtime::RawWriter raw_audio(raw_node, "audio", "daf_msgs::BinauralAudio", "latched");
  daf::runtime::RawWriter raw_rgbd(raw_node, "rgbd", "daf_msgs::RgbdFrame", "latched");
  daf::runtime::RawWriter raw_action(raw_node, "action", "daf_msgs::AgentAction", "command");
  // Every writer matched with every reader of the stack before anything is sent.
  ASSERT_TRUE(start->wait_for_subscribers(4, 10s) && raw_start.wait_for_readers(4, 10s));
  ASSERT_TRUE(pose->wait_for_subscribers(3, 10s) && raw_pose.wait_for_readers(3, 10s));
  ASSERT_TRUE(audio->wait_for_subscribers(2, 10s) && raw_audio.wait_for_readers(2, 10s));
  for (auto* w : {&raw_occupancy, &raw_candidates, &raw_loss, &raw_inference, &raw_rgbd, &raw_action})
    ASSERT_TRUE(w->wait_for_readers(1, 10s));
  ASSERT_TRUE(occupancy->wait_for_subscribers(1, 10s) && candidates->wait_for_subscribers(1, 10s) &&
              loss->wait_for_subscribers(1, 10s) && daf_inf->wait_for_subscribers(1, 10s) &&
              modular_inf->wait_for_subscribers(1, 10s) && truth->wait_for_subscribers(1, 10s) &&
              rgbd->wait_for_subscribers(1, 10s) && action->wait_for_subscribers(1, 10s));

  const std::uint64_t old = 1;  // an episode id older than any the simulator plays (seed * 100000 + ...)
  const auto ep = [&] { return now.first; };
  const auto step = [&] { return now.second; };
  // A sequence claiming 2^31 elements, in a payload of a few bytes.
  const auto huge_sequence = [](std::size_t fixed_bytes) {
    std::vector<unsigned char> body(fixed_bytes, 0);
    for (unsigned char c : {0x00, 0x00, 0x00, 0x80}) body.push_back(c);
    return daf::runtime::cdr_le(body);
  };
  const std::vector<unsigned char> truncated = daf::runtime::cdr_le({1, 2, 3, 4, 5});
  const std::string undecodable = "could not be decoded";

  std::vector<Case> cases = {
      // Bytes that do not decode, on every topic.
      {"truncated EpisodeStart", [&] { return raw_start.write(truncated); }, kStartReaders, undecodable},
      {"truncated Pose2D", [&] { return raw_pose.write(truncated); }, kPoseReaders, undecodable},
      {"OccupancyGrid with a 2^31-cell sequence", [&] { return raw_occupancy.write(huge_sequence(64)); }, {"agent"}, undecodable},
      {"truncated ObjectCandidates", [&] { return raw_candidates.write(truncated); }, {"agent"}, undecodable},
      {"LossMap with a 2^31-value sequence", [&] { return raw_loss.write(huge_sequence(64)); }, {"agent"}, undecodable},
      {"truncated SoundInference", [&] { return raw_inference.write(truncated); }, {"agent"}, undecodable},
      {"BinauralAudio with a 2^31-sample sequence", [&] { return raw_audio.write(huge_sequence(32)); }, kAudioReaders, undecodable},
      {"RgbdFrame with an unknown encapsulation", [&] { return raw_rgbd.write({0x7f, 0x7f, 0, 0, 1, 2, 3, 4}); }, {"vision_mapper"}, undecodable},
      {"truncated AgentAction", [&] { return raw_action.write(truncated); }, {"sim_bridge"}, undecodable},
      // Messages that decode but are not consistent.
      {"EpisodeStart with a negative stamp",
       [&] {
         auto m = with_header<daf_msgs::EpisodeStart>(ep() + 1, 0);
         m.header().stamp_ns(-5);
         return start->publish(m);
       },
       kStartReaders, "header.stamp_ns is negative"},
      {"Pose2D with NaN", [&] {
         auto m = with_header<daf_msgs::Pose2D>(ep(), step() + 1);
         m.x(std::nan(""));
         return pose->publish(m);
       }, kPoseReaders, "x is not finite"},
      {"OccupancyGrid whose cells disagree with its size", [&] {
         auto m = with_header<daf_msgs::OccupancyGrid>(ep(), step() + 1);
         m.info(grid(100));
         m.cells().assign(10, 0);
         m.confidence().assign(10000, 0.5f);
         return occupancy->publish(m);
       }, {"agent"}, "cells has 10 elements, expected 10000"},
      {"OccupancyGrid of 100000 x 100000 cells", [&] {
         auto m = with_header<daf_msgs::OccupancyGrid>(ep(), step() + 1);
         m.info(grid(100000));
         return occupancy->publish(m);
       }, {"agent"}, "exceeds"},
      {"ObjectCandidates with a NaN position", [&] {
         auto m = with_header<daf_msgs::ObjectCandidates>(ep(), step() + 1);
         daf_msgs::ObjectCandidate c;
         c.x(std::nan(""));
         m.candidates().push_back(c);
         return candidates->publish(m);
       }, {"agent"}, "non-finite position"},
      {"LossMap with NaN values", [&] {
         auto m = with_header<daf_msgs::LossMap>(ep(), 0);
         m.info(grid(4));
         m.values().assign(16, std::nanf(""));
         return loss->publish(m);
       }, {"agent"}, "values contain NaN"},
      {"SoundInference with a probability of 7", [&] {
         auto m = inference(ep(), 0);
         m.category_prob()[3] = 7.0f;
         return daf_inf->publish(m);
       }, {"agent"}, "category_prob holds a value outside [0, 1]"},
      {"BinauralAudio whose samples are not whole frames", [&] {
         auto m = with_header<daf_msgs::BinauralAudio>(ep(), 0);
         m.sample_rate(44100);
         m.channels(2);
         m.samples().assign(1001, 0.0f);
         return audio->publish(m);
       }, kAudioReaders, "not a multiple of"},
      {"BinauralAudio at a sample rate of 4294967295 Hz (a negative size)", [&] {
         auto m = with_header<daf_msgs::BinauralAudio>(ep(), 0);
         m.sample_rate(static_cast<std::uint32_t>(-1));
         m.channels(2);
         m.samples().assign(2, 0.0f);
         return audio->publish(m);
       }, kAudioReaders, "sample_rate 4294967295 is out of range"},
      {"RgbdFrame whose depth disagrees with its size", [&] {
         auto m = with_header<daf_msgs::RgbdFrame>(ep(), step() + 1);
         m.width(4);
         m.height(4);
         m.rgb().assign(48, 0);
         m.depth().assign(3, 1.0f);
         return rgbd->publish(m);
       }, {"vision_mapper"}, "depth has 3 elements, expected 16"},
      {"RgbdFrame of 4294967295 x 2 pixels", [&] {
         auto m = with_header<daf_msgs::RgbdFrame>(ep(), step() + 1);
         m.width(static_cast<std::uint32_t>(-1));
         m.height(2);
         return rgbd->publish(m);
       }, {"vision_mapper"}, "image size 4294967295 x 2 is out of range"},
      {"AgentAction 99", [&] {
         auto m = with_header<daf_msgs::AgentAction>(ep(), 0);
         m.action(static_cast<daf_msgs::ActionType>(99));
         m.step(step());
         return action->publish(m);
       }, {"sim_bridge"}, "action 99 is not a known action"},
      // Well-formed messages of the wrong time.
      {"EpisodeStart of an older episode", [&] { return start->publish(with_header<daf_msgs::EpisodeStart>(old, 0)); }, kStartReaders,
       "is older than the current"},
      {"Pose2D of an older episode", [&] { return pose->publish(with_header<daf_msgs::Pose2D>(old, 7)); }, kPoseReaders,
       "of episode 1, older than the current"},
      {"Pose2D of a stale step", [&] { return pose->publish(with_header<daf_msgs::Pose2D>(ep(), 0)); }, kPoseReaders,
       "stale: step 0|older than the current"},  // older if the episode ended meanwhile
      {"OccupancyGrid of an older episode", [&] {
         auto m = with_header<daf_msgs::OccupancyGrid>(old, 3);
         m.info(grid(2));
         m.cells().assign(4, 0);
         m.confidence().assign(4, 0.0f);
         return occupancy->publish(m);
       }, {"agent"}, "occupancy: of episode 1"},
      {"ObjectCandidates of an older episode", [&] { return candidates->publish(with_header<daf_msgs::ObjectCandidates>(old, 3)); },
       {"agent"}, "candidates: of episode 1"},
      {"LossMap of an older episode", [&] {
         auto m = with_header<daf_msgs::LossMap>(old, 0);
         m.info(grid(2));
         m.values().assign(4, 0.0f);
         return loss->publish(m);
       }, {"agent"}, "loss_map: of episode 1"},
      {"SoundInference of an older episode", [&] { return daf_inf->publish(inference(old, 0)); }, {"agent"}, "daf inference: of episode 1"},
      {"modular SoundInference of an older episode", [&] { return modular_inf->publish(inference(old, 0)); }, {"agent"},
       "modular inference: of episode 1"},
      {"truth SoundInference of an older episode", [&] { return truth->publish(inference(old, 0)); }, {"agent"},
       "truth inference: of episode 1"},
      {"BinauralAudio of an older episode", [&] {
         auto m = with_header<daf_msgs::BinauralAudio>(old, 0);
         m.sample_rate(44100);
         m.channels(2);
         m.samples().assign(4410 * 2, 0.0f);
         return audio->publish(m);
       }, kAudioReaders, "audio: of episode 1"},
      {"RgbdFrame of an older episode", [&] {
         auto m = with_header<daf_msgs::RgbdFrame>(old, 2);
         m.width(2);
         m.height(2);
         m.rgb().assign(12, 0);
         m.depth().assign(4, 1.0f);
         m.intrinsics().fx(1);
         m.intrinsics().fy(1);
         m.camera_pose().qw(1);
         return rgbd->publish(m);
       }, {"vision_mapper"}, "rgbd: of episode 1"},
      {"AgentAction of an older episode", [&] {
         auto m = with_header<daf_msgs::AgentAction>(old, 0);
         m.step(step());
         return action->publish(m);
       }, {"sim_bridge"}, "stale_episode"},
      {"AgentAction of a stale step", [&] {
         auto m = with_header<daf_msgs::AgentAction>(ep(), 0);
         m.step(0);
         return action->publish(m);
       }, {"sim_bridge"}, "stale_step|stale_episode"},
      {"AgentAction of a step far ahead", [&] {
         auto m = with_header<daf_msgs::AgentAction>(ep(), 0);
         m.step(step() + 1000);
         return action->publish(m);
       }, {"sim_bridge"}, "future_step"},
  };

  const auto first_episode = ep();
  std::string missed, held_back;
  for (const auto& c : cases) {
    if (hostile.process.wait_for(0s) == std::future_status::ready) {
      missed += "  the stack ended before '" + c.what + "' was sent\n";
      break;
    }
    // Steps move on: refresh the episode and step each case is aimed at.
    while (const auto p = pose_in->take(0ms)) now = {p->header().episode_id(), p->header().seq()};
    if (c.expect.rfind("stale", 0) == 0) {
      ASSERT_TRUE(wait_step(2));
    }
    ASSERT_TRUE(c.send()) << "could not send: " << c.what;
    bool resent = false;
    for (const auto& reader : c.readers) {
      if (health.wait_for(reader, c.expect, 4s)) continue;
      // Seen with Fast DDS 2.9: a writer's first sample, acknowledged by the
      // reader, held back until the writer's next one. Sent again once.
      if (!resent) {
        resent = true;
        held_back += "  " + c.what + " (" + reader + ")\n";
        ASSERT_TRUE(c.send());
      }
      if (!health.wait_for(reader, c.expect, 8s)) missed += "  " + reader + " did not report " + c.what + " ('" + c.expect + "')\n";
    }
  }
  while (const auto p = pose_in->take(0ms)) now = {p->header().episode_id(), p->header().seq()};
  std::cout << "hostile messages sent in episodes " << first_episode % 100000 - 1 << " to " << ep() % 100000 - 1 << "\n";
  if (!held_back.empty()) std::cout << "sent twice (the first was held back):\n" << held_back;
  const auto r = hostile.process.get();
  EXPECT_TRUE(missed.empty()) << missed << "errors reported:\n" << health.dump() << "launch output:\n" << r.output;
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.find("killed by signal"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("it is required, stopping the launch"), std::string::npos) << r.output;

  const auto got = episodes(hostile.dir);
  ASSERT_EQ(got.size(), expected.size()) << r.output;
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i]["actions"], expected[i]["actions"]) << "episode " << i << " took other actions under hostile input";
    EXPECT_EQ(got[i]["outcome"]["reason"], expected[i]["outcome"]["reason"]) << "episode " << i;
    EXPECT_EQ(got[i]["outcome"]["success"], expected[i]["outcome"]["success"]) << "episode " << i;
  }
  fs::remove_all(clean.dir);
  fs::remove_all(hostile.dir);
}

}  // namespace
