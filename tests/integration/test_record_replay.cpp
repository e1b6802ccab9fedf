// Record and replay: the whole stack plays one episode while dafctl record
// captures every topic the agent reads and the actions it sends. Then, on a
// fresh domain, a fresh agent alone is fed the recording by dafctl play in
// lockstep, and the actions it answered with (play --answers) are the same
// actions, for the same steps, as in the live episode.
#include <gtest/gtest.h>
#include <thread>
#include <sstream>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <iostream>
#include <set>

#include "bag_file.hpp"
#include "daf/runtime/messages.hpp"
#include "support/process.hpp"
#include "support/stack_yaml.hpp"
#include "support/test_domain.hpp"

namespace {

namespace fs = std::filesystem;
using daf::test::run_process;
using daf::test::spawn_process;

const std::string kBin = DAF_BIN_DIR;

// (step, action) of every AgentAction in a recording.
std::vector<std::pair<std::uint32_t, int>> actions_in(const std::string& file) {
  const daf::bag::BagReader bag(file);
  std::vector<std::int64_t> ids;
  for (const auto& t : bag.topics())
    if (t.type == "daf_msgs::AgentAction") ids.push_back(t.id);
  std::vector<std::pair<std::uint32_t, int>> out;
  if (ids.empty()) return out;
  bag.for_each(ids, [&](const daf::bag::MessageRecord& m) {
    daf::runtime::MessageTraits<daf_msgs::AgentAction>::TypeSupport type;
    eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(m.data.size()));
    std::copy(m.data.begin(), m.data.end(), payload.data);
    payload.length = static_cast<std::uint32_t>(m.data.size());
    daf_msgs::AgentAction a;
    EXPECT_TRUE(type.deserialize(&payload, &a));
    out.emplace_back(a.step(), static_cast<int>(a.action()));
    return true;
  });
  return out;
}

// header.seq of a stack message from its CDR bytes: every type starts with
// MessageHeader {int64 stamp_ns, string frame_id, uint64 episode_id, uint32 seq}.
std::uint32_t header_seq(const std::vector<std::uint8_t>& cdr) {
  const auto u32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (int i = 3; i >= 0; --i) v = (v << 8) | cdr.at(4 + at + static_cast<std::size_t>(i));
    return v;
  };
  std::size_t at = 8 + 4 + u32(8);  // past stamp_ns and frame_id (length, then chars with the NUL)
  at = (at + 7) / 8 * 8 + 8;        // episode_id, aligned to 8
  return u32(at);
}

// What the live recording lacks for the replay to be the same episode: a
// per-step topic without every step from 0 to its last, or a topic with no
// message. (A recorder that discovers a latched writer late gets only its
// newest sample, so on a loaded machine the first steps can be missing.)
std::string incomplete(const std::string& file, const std::vector<std::string>& topics) {
  const daf::bag::BagReader bag(file);
  std::string missing;
  for (const auto& name : topics) {
    std::int64_t id = -1;
    for (const auto& t : bag.topics())
      if (t.name == name) id = t.id;
    std::set<std::uint32_t> seqs;
    if (id >= 0)
      bag.for_each({id}, [&](const daf::bag::MessageRecord& m) {
        seqs.insert(header_seq(m.data));
        return true;
      });
    const bool per_step = name.find("pose") != std::string::npos || name.find("occupancy") != std::string::npos ||
                          name.find("candidates") != std::string::npos;
    if (seqs.empty()) missing += " " + name + " (none)";
    else if (per_step && (*seqs.begin() != 0 || *seqs.rbegin() + 1 != seqs.size()))
      missing += " " + name + " (steps " + std::to_string(*seqs.begin()) + ".." + std::to_string(*seqs.rbegin()) + ", " +
                 std::to_string(seqs.size()) + " of them)";
  }
  return missing;
}

// dafctl record, its output in `log`, once it says it is subscribing (-1 if it never does).
int start_recorder(const std::string& out, const std::string& topics, const fs::path& log) {
  const int pid = spawn_process("/bin/sh", {"-c", "exec '" + kBin + "/dafctl' record --out '" + out + "' --topics '" + topics +
                                                      "' --wait 60 > '" + log.string() + "' 2>&1"});
  for (int i = 0; i < 600; ++i) {
    std::ifstream in(log);
    std::stringstream text;
    text << in.rdbuf();
    if (text.str().find("record: subscribing to") != std::string::npos) return pid;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ADD_FAILURE() << "dafctl record did not start within 30 s";
  return pid;
}

// SIGINT, then the exit status (a recorder closes its file on SIGINT).
int stop(int pid) {
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

TEST(RecordReplay, AReplayedEpisodeGivesTheSameDecisions) {
  auto options = daf::test::isolated_options();  // exports DAF_DOMAIN_ID and DAF_TOPIC_PREFIX
  const std::string prefix = options.topic_prefix;
  const fs::path dir = fs::temp_directory_path() / ("record_replay_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string launch = (dir / "stack.yaml").string();
  daf::test::StackYaml stack;
  stack.seed = 5;
  stack.records = (dir / "episodes.jsonl").string();
  // The recorder must have found every writer before the episode: the
  // modular predictor's one latched sample, published at once, was missed
  // by late-joining recorders in about half of the recordings (the recorder
  // subscribed 0.7 to 1.5 s after the start, with nothing delivered).
  stack.sim_params = ", start_timeout: 60, start_delay: 3";
  std::ofstream(launch) << stack_yaml(stack);
  std::string inputs;
  for (const char* t : {"episode_start", "pose", "occupancy", "candidates", "inference", "modular_inference", "loss_map"})
    inputs += (inputs.empty() ? "" : ",") + prefix + t;
  const std::string live = (dir / "live.db3").string(), answers = (dir / "answers.jsonl").string();

  // 1. The live episode, recorded.
  // The recorder must be up before the stack: on a loaded machine a short
  // episode could end before a late recorder saw its writers (seen in CI).
  // A recording that still lacks a step (see incomplete) is made again, up
  // to 5 times: the replay can only repeat what was recorded. (In one loaded
  // run the first two lacked the modular predictor's one latched sample.)
  std::vector<std::string> input_topics;
  for (std::size_t a = 0, b; a < inputs.size(); a = b + 1) {
    b = std::min(inputs.find(',', a), inputs.size());
    input_topics.push_back(inputs.substr(a, b - a));
  }
  std::string missing;
  for (int attempt = 1; attempt <= 5; ++attempt) {
    fs::remove(live);
    fs::remove(dir / "episodes.jsonl");
    const int recorder = start_recorder(live, inputs + "," + prefix + "action", dir / "record_live.log");
    const auto run =
        run_process({kBin + "/dafctl", "--domain", std::to_string(options.domain_id), "--prefix", prefix, "launch", launch}, 180);
    ASSERT_EQ(run.exit_code, 0) << run.output;
    EXPECT_EQ(stop(recorder), 0);
    missing = incomplete(live, input_topics);
    if (missing.empty()) break;
    std::ifstream log(dir / "record_live.log");
    std::cout << "live recording " << attempt << " lacks:" << missing << "; recording again. The recorder said:\n" << log.rdbuf();
  }
  ASSERT_TRUE(missing.empty()) << "5 live recordings lacked:" << missing;
  const auto original = actions_in(live);
  ASSERT_GE(original.size(), 3u) << "the live episode sent too few actions";
  {
    std::ifstream in(dir / "episodes.jsonl");
    std::string line;
    ASSERT_TRUE(std::getline(in, line));
    EXPECT_EQ(nlohmann::json::parse(line)["actions"].size(), original.size()) << "the recording missed actions";
  }

  // 2. A fresh agent on a fresh domain (claimed like the first), fed the
  // recording in lockstep: each recorded action is a wait for the agent's
  // own, as the simulator waits live. (Played by the clock instead, even at a
  // fifth of the speed, an agent starved of CPU by the tests beside it
  // answered only the newest of several steps: seen in a flakiness run.)
  // The agent's actions are the ones the player waited for (--answers): a
  // second recorder started beside the agent once matched its writer only
  // after the 25 steps had gone (a flakiness run, 2026-12-19).
  setenv("DAF_DOMAIN_ID", std::to_string(daf::test::claim_domain(daf::test::test_seed() + 97)).c_str(), 1);
  const int agent = spawn_process(kBin + "/daf_agent", {"--set", "position_source=daf", "--set", "category_source=daf", "--set", "use_loss_map=true"});
  const auto play = run_process({kBin + "/dafctl", "play", live, "--topics", inputs, "--wait", "10", "--lockstep", prefix + "action",
                                  "--lockstep-timeout", "20", "--answers", answers},
                                 180);
  EXPECT_EQ(play.exit_code, 0) << play.output;
  stop(agent);
  std::vector<std::pair<std::uint32_t, int>> again;
  std::ifstream answered(answers);
  for (std::string line; std::getline(answered, line);) {
    const auto a = nlohmann::json::parse(line);
    again.emplace_back(a["step"].get<std::uint32_t>(), a["action"].get<int>());
  }
  EXPECT_EQ(again, original) << again.size() << " replayed actions against " << original.size() << " live ones";

  // Bad input: a lockstep topic that does not hold actions, or was not recorded.
  const auto wrong = run_process({kBin + "/dafctl", "play", live, "--lockstep", prefix + "pose"}, 30);
  EXPECT_EQ(wrong.exit_code, 2) << wrong.output;
  EXPECT_NE(wrong.output.find("holds daf_msgs::Pose2D, not daf_msgs::AgentAction"), std::string::npos) << wrong.output;
  const auto absent = run_process({kBin + "/dafctl", "play", live, "--lockstep", prefix + "nosuch"}, 30);
  EXPECT_EQ(absent.exit_code, 2) << absent.output;
  EXPECT_NE(absent.output.find("no topic '" + prefix + "nosuch' was recorded (--lockstep)"), std::string::npos) << absent.output;
  const auto unpaced = run_process({kBin + "/dafctl", "play", live, "--answers", answers}, 30);
  EXPECT_EQ(unpaced.exit_code, 2) << unpaced.output;
  EXPECT_NE(unpaced.output.find("--answers needs --lockstep"), std::string::npos) << unpaced.output;
  fs::remove_all(dir);
}

}  // namespace
