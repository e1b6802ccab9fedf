// Faults: kill -9 of each component in turn in the middle of an episode of
// the whole stack under dafctl launch. The launcher restarts it (restart:
// on-failure), it gets back the latched state it needs, and the episode
// either goes on to a normal end or, when the simulator itself was killed,
// is recorded as failed ("interrupted") and the next one is played. Both
// episodes are recorded, the launch ends cleanly, and no shared-memory file
// is left behind.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <future>
#include <nlohmann/json.hpp>
#include <set>

#include "daf/runtime/node.hpp"
#include "support/process.hpp"
#include "support/stack_yaml.hpp"
#include "support/test_domain.hpp"

namespace {

namespace fs = std::filesystem;

const std::string kBin = DAF_BIN_DIR;

std::string stack(const fs::path& dir) {
  daf::test::StackYaml s;
  s.episodes = 2;
  s.seed = 9;
  s.records = (dir / "episodes.jsonl").string();
  s.per_component = ", restart: on-failure, max_restarts: 2, backoff: 0.2";
  return stack_yaml(s);
}

// The pid of this test's component `name` (the supervisor names each child in its environment).
int component_pid(const std::string& name, int domain) {
  const auto named = daf::test::processes_with_env("DAF_COMPONENT_NAME=" + name);
  const auto ours = daf::test::processes_with_env("DAF_DOMAIN_ID=" + std::to_string(domain));
  for (const int p : named)
    if (std::find(ours.begin(), ours.end(), p) != ours.end()) return p;
  return -1;
}

class Faults : public ::testing::TestWithParam<std::string> {};

TEST_P(Faults, KillNineMidEpisodeIsSurvived) {
  const std::string victim = GetParam();
  const auto options = daf::test::isolated_options();
  const double since = daf::test::now_epoch_s();
  const fs::path dir = fs::temp_directory_path() / ("faults_" + victim + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "stack.yaml") << stack(dir);
  auto launch = std::async(std::launch::async, [&] {
    return daf::test::run_process({kBin + "/dafctl", "--domain", std::to_string(options.domain_id), "--prefix", options.topic_prefix,
                                   "launch", (dir / "stack.yaml").string()},
                                  240);
  });
  // Mid-episode: the first episode's sixth step.
  {
    daf::runtime::Node node(options);
    auto pose = node.make_subscriber<daf_msgs::Pose2D>("pose", "latched");
    bool mid = false;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (!mid && std::chrono::steady_clock::now() < deadline)
      if (const auto p = pose->take(std::chrono::milliseconds(200))) mid = p->header().seq() >= 6;
    ASSERT_TRUE(mid) << "the episode never reached step 6";
  }
  const int pid = component_pid(victim, options.domain_id);
  ASSERT_GT(pid, 0) << "no process of " << victim;
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  const auto r = launch.get();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find(victim + " was killed by signal 9"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("restarting"), std::string::npos) << r.output;

  std::ifstream in(dir / "episodes.jsonl");
  std::vector<nlohmann::json> episodes;
  for (std::string line; std::getline(in, line);) episodes.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(episodes.size(), 2u) << r.output;
  const std::string first = episodes[0]["outcome"]["reason"];
  if (victim == "sim_bridge") {
    EXPECT_EQ(first.rfind("interrupted", 0), 0u) << first;
  } else {
    EXPECT_EQ(first.find("timeout"), std::string::npos) << "the episode stalled: " << first;
    EXPECT_GT(episodes[0]["outcome"]["actions"].get<int>(), 6);
  }
  EXPECT_TRUE(episodes[1]["outcome"]["done"].get<bool>());
  EXPECT_EQ(episodes[1]["outcome"]["reason"].get<std::string>().find("timeout"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "episodes.jsonl.playing"));
  const auto leaked = daf::test::leaked_shm_files(since);
  std::string names;
  for (const auto& f : leaked) names += " " + f;
  EXPECT_TRUE(leaked.empty()) << leaked.size() << " shared-memory files left:" << names << "\nlaunch output, end:\n"
                              << r.output.substr(r.output.size() > 1500 ? r.output.size() - 1500 : 0);
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(EachComponent, Faults,
                         ::testing::Values("sim_bridge", "sound_perception", "modular_predictor", "vision_mapper", "agent"),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

}  // namespace
