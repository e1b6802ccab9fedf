// The conformance kit (dafctl sim conform) against two agents that follow
// docs/simulator-contract.md: the Cyclone DDS agent in C (another vendor,
// written from the contract) and the stack's own agent side (dafctl launch
// config/launch/agent_side.yaml: both sound perception processes, the vision
// mapper and the agent). Every clause must pass. And the kit must be able to
// fail: an agent that answers nothing fails its clauses and the kit exits 1.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <regex>
#include <string>

#include "support/process.hpp"
#include "support/test_domain.hpp"

namespace {

namespace fs = std::filesystem;

const std::string kDafctl = DAF_BIN_DIR "/dafctl";
constexpr int kClauses = 12;

struct Kit {
  daf::test::ProcessResult result;
  int passed = 0, failed = 0;
  fs::path out;  // the kit's logs and records: kept when the test fails
  ~Kit() {
    if (!::testing::Test::HasFailure()) fs::remove_all(out);
    else std::cout << "the kit's logs are kept in " << out.string() << std::endl;
  }
};

void run_kit(Kit& k, const std::string& tag, const std::vector<std::string>& agent, const std::vector<std::string>& env = {},
             const std::vector<std::string>& kit_options = {}) {
  const auto o = daf::test::isolated_options();
  const fs::path out = fs::temp_directory_path() / ("conform_" + tag + "_" + std::to_string(getpid()));
  fs::remove_all(out);
  // From the source tree: the agent side's launch file names its models relative to it.
  EXPECT_EQ(::chdir(DAF_SOURCE_DIR), 0);
  std::vector<std::string> argv{kDafctl, "--domain", std::to_string(o.domain_id), "--prefix", o.topic_prefix, "sim", "conform",
                                "--out", out.string()};
  argv.insert(argv.end(), kit_options.begin(), kit_options.end());
  argv.push_back("--");
  argv.insert(argv.end(), agent.begin(), agent.end());
  k.out = out;
  k.result = daf::test::run_process(argv, 600, env);
  const std::regex pass("(^|\n)pass  "), fail("(^|\n)FAIL  ");
  k.passed = static_cast<int>(std::distance(std::sregex_iterator(k.result.output.begin(), k.result.output.end(), pass), {}));
  k.failed = static_cast<int>(std::distance(std::sregex_iterator(k.result.output.begin(), k.result.output.end(), fail), {}));
}

TEST(Conformance, TheCycloneAgentPassesEveryClause) {
  Kit k;
  run_kit(k, "cyclone", {CYCLONE_AGENT_PATH, "{domain}", "{prefix}", "1", "120"},
             {"CYCLONEDDS_URI=file://" DAF_SOURCE_DIR "/config/qos/cyclone_loopback.xml"});
  EXPECT_EQ(k.result.exit_code, 0) << k.result.output;
  EXPECT_EQ(k.passed, kClauses) << k.result.output;
  EXPECT_EQ(k.failed, 0) << k.result.output;
  // It slides the torso down, up, and up past the top (cyclone_agent.c).
  EXPECT_NE(k.result.output.find("3 torso actions: 2 slides, 1 at an end"), std::string::npos) << k.result.output;
}

TEST(Conformance, TheStacksAgentSidePassesEveryClause) {
  Kit k;
  run_kit(k, "stack", {kDafctl, "launch", DAF_SOURCE_DIR "/config/launch/agent_side.yaml"});
  EXPECT_EQ(k.result.exit_code, 0) << k.result.output;
  EXPECT_EQ(k.passed, kClauses) << k.result.output;
  EXPECT_EQ(k.failed, 0) << k.result.output;
  EXPECT_NE(k.result.output.find("the agent never used the torso"), std::string::npos) << k.result.output;  // the four-action peer
}

TEST(Conformance, AnAgentThatNeverAnswersFails) {
  // `sleep` joins no domain: every episode times out.
  Kit k;
  run_kit(k, "silent", {"/bin/sleep", "600"}, {},
             {"--wait-for-agent", "1", "--start-timeout", "2", "--step-timeout", "2", "--join-delay", "1"});
  EXPECT_EQ(k.result.exit_code, 1) << k.result.output;
  EXPECT_GT(k.failed, 0) << k.result.output;
}

}  // namespace
