// A short end-to-end evaluation: dafctl eval-nav starts the whole stack
// (sim_bridge, the DAF and the modular predictor, vision_mapper, the agent)
// as separate processes over DDS for 4 episodes of the full agent and of the
// oracle, and writes its JSON, the per-episode records and the figures.
// With the simulator's labels an episode is repeatable action for action
// (docs/agent.md), so the floor on what the agents find never flakes, and an
// agent that stops finding objects fails it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "support/process.hpp"
#include "support/test_domain.hpp"

namespace {

namespace fs = std::filesystem;

TEST(EvalNav, FourEpisodesOfTheFullAgentAndTheOracleEndToEnd) {
  (void)daf::test::isolated_options();  // eval-nav runs on the test's claimed domain (DAF_DOMAIN_ID)
  const fs::path dir = fs::temp_directory_path() / ("eval_nav_" + std::to_string(getpid()));
  fs::remove_all(dir);
  const auto r = daf::test::run_process({std::string(DAF_BIN_DIR) + "/dafctl", "eval-nav", "--episodes", "4", "--seed", "4",
                                         "--variants", "full,oracle", "--segmentation", "oracle", "--launch",
                                         std::string(DAF_SOURCE_DIR) + "/config/launch/find_fallen.yaml", "--out",
                                         (dir / "out").string(), "--json", (dir / "nav.json").string(), "--figures",
                                         (dir / "figures").string(), "--figure-episodes", "1"},
                                        400);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("variant"), std::string::npos) << r.output;
  std::ifstream in(dir / "nav.json");
  const auto j = nlohmann::json::parse(in);
  const auto& full = j.at("splits").at("test").at("full");
  EXPECT_EQ(full.at("episodes"), 4);
  for (const char* k : {"sr", "spl", "sna"}) {
    EXPECT_GE(full.at(k).get<double>(), 0.0);
    EXPECT_LE(full.at(k).get<double>(), 1.0);
  }
  EXPECT_LE(full.at("spl").get<double>(), full.at("sr").get<double>());  // SPL <= SR by definition
  for (const char* k : {"timeouts", "wrong_claims", "seconds_per_full_episode", "failures", "failures_claim_was_possible"})
    EXPECT_TRUE(full.contains(k)) << k;
  // The floor: both found 3 of these 4 objects when this test was written
  // (2026-12-17; the same actions in two runs); at least 2 must be found.
  const auto& oracle = j.at("splits").at("test").at("oracle");
  EXPECT_GE(oracle.at("sr").get<double>(), 0.5) << "the oracle (true position and category) found fewer than 2 of 4 objects";
  EXPECT_GE(full.at("sr").get<double>(), 0.5) << "the full agent (belief search) found fewer than 2 of 4 objects";
  // Every episode ended and was recorded with its actions and outcome.
  std::ifstream rec(dir / "out" / "test_full.jsonl");
  int lines = 0;
  for (std::string line; std::getline(rec, line); ++lines) {
    const auto e = nlohmann::json::parse(line);
    EXPECT_TRUE(e["outcome"]["done"].get<bool>());
    EXPECT_EQ(e["actions"].size(), e["outcome"]["actions"].get<std::size_t>());
    EXPECT_LE(e["outcome"]["actions"].get<int>(), 200);
    EXPECT_EQ(e["ignored_actions"].value("stale_episode", 0), 0) << "the agent answered for another episode";
  }
  EXPECT_EQ(lines, 4);
  // One figure of each variant: of its first episode whose maps the watcher
  // saw (CI once missed episode 0's: discovery outlasted the start delay).
  for (const std::string variant : {"full", "oracle"}) {
    int figures = 0;
    for (const auto& f : fs::directory_iterator(dir / "figures"))
      figures += f.path().filename().string().rfind("test_" + variant + "_", 0) == 0 && f.path().extension() == ".png";
    EXPECT_EQ(figures, 1) << variant << ": --figure-episodes 1 draws one figure";
  }
  fs::remove_all(dir);
}

// A mistyped agent setting: the agent refuses it at start, and eval-nav's
// error names the key the agent refused, not only the log to read.
TEST(EvalNav, AStackThatEndsEarlyIsReportedWithItsFirstError) {
  (void)daf::test::isolated_options();
  const fs::path dir = fs::temp_directory_path() / ("eval_nav_bad_" + std::to_string(getpid()));
  fs::remove_all(dir);
  const auto r = daf::test::run_process({std::string(DAF_BIN_DIR) + "/dafctl", "eval-nav", "--episodes", "1", "--variants", "full",
                                         "--segmentation", "oracle", "--agent-param", "claim_radiu=0.6", "--out", (dir / "out").string()},
                                        120);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("after 0 of 1 episodes"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("first error: [agent]"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("claim_radiu: unknown key"), std::string::npos) << r.output;
  fs::remove_all(dir);
}

// The claim rule's settings are checked when the agent starts: a rule it
// does not know and a category chance out of (0, 1] are named errors with
// the config exit code, before any step.
TEST(EvalNav, TheAgentRefusesAClaimRuleItDoesNotKnow) {
  (void)daf::test::isolated_options();
  const std::string agent = std::string(DAF_BIN_DIR) + "/daf_agent";
  const auto rule = daf::test::run_process({agent, "--set", "claim_evidence=maybe"}, 60);
  EXPECT_EQ(rule.exit_code, 2) << rule.output;
  EXPECT_NE(rule.output.find("claim_evidence: expected both or either, got 'maybe'"), std::string::npos) << rule.output;
  const auto chance = daf::test::run_process({agent, "--set", "category_chance=0"}, 60);
  EXPECT_EQ(chance.exit_code, 2) << chance.output;
  EXPECT_NE(chance.output.find("category_chance: must be in (0, 1], not 0"), std::string::npos) << chance.output;
}

// A sharded evaluation (eval-nav --shard K/N, docs/slurm.md): the parts
// merged give the unsharded run's metrics and, but for the wall times, its
// records line for line; each episode plays the same whatever came before
// it (the agent's random draws restart from the seed and the episode's id:
// the random agent, which draws at every exploration goal, shows it).
std::vector<nlohmann::json> records_without_timing(const fs::path& file) {
  std::vector<nlohmann::json> out;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) {
    auto r = nlohmann::json::parse(line);
    r.erase("wall_seconds");
    out.push_back(r);
  }
  return out;
}

daf::test::ProcessResult eval_nav(const fs::path& out, const std::string& shard, const std::string& jobs = "1",
                                  const std::string& threads = "0") {
  return daf::test::run_process({std::string(DAF_BIN_DIR) + "/dafctl", "eval-nav", "--episodes", "3", "--seed", "5", "--split", "val",
                                 "--variants", "random", "--segmentation", "oracle", "--out", out.string(), "--shard", shard, "--jobs", jobs,
                                 "--threads", threads},
                                300);
}

TEST(EvalNav, TwoShardsMergedEqualTheUnshardedRunAndBadPartsAreRefused) {
  (void)daf::test::isolated_options();
  const fs::path dir = fs::temp_directory_path() / ("eval_nav_shards_" + std::to_string(getpid()));
  fs::remove_all(dir);
  for (const char* spec : {"2/2", "0/0", "1", "x/2"}) {  // refused before anything is written
    const auto r = eval_nav(dir / "bad", spec);
    EXPECT_EQ(r.exit_code, 2) << spec;
    EXPECT_NE(r.output.find(std::string("--shard ") + spec), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir / "bad")) << spec;
  }
  for (const char* jobs : {"0", "65"}) {
    const auto r = eval_nav(dir / "bad", "0/1", jobs);
    EXPECT_EQ(r.exit_code, 2) << jobs;
    EXPECT_NE(r.output.find(std::string("--jobs ") + jobs), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir / "bad")) << jobs;
  }
  for (const char* threads : {"-1", "65"}) {
    const auto r = eval_nav(dir / "bad", "0/1", "1", threads);
    EXPECT_EQ(r.exit_code, 2) << threads;
    EXPECT_NE(r.output.find(std::string("--threads ") + threads), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir / "bad")) << threads;
  }
  for (const auto& [out, shard] : {std::pair{"whole", "0/1"}, {"part0", "0/2"}, {"part1", "1/2"}}) {
    const auto r = eval_nav(dir / out, shard);
    ASSERT_EQ(r.exit_code, 0) << shard << "\n" << r.output;
  }
  // Part 1 of 2 again, as two stacks side by side (--jobs 2: parts 1/4 and
  // 3/4, merged, each rendering on one thread, --threads' default for two
  // stacks on this 2-core machine): the same records as the one stack's part. Each stack
  // leases a domain of its own (leases keep tests apart too), so the test's
  // one domain is not named; named, it is refused.
  const auto one_domain = eval_nav(dir / "bad", "1/2", "2");
  EXPECT_EQ(one_domain.exit_code, 2);
  EXPECT_NE(one_domain.output.find("every stack needs a DDS domain of its own"), std::string::npos) << one_domain.output;
  unsetenv("DAF_DOMAIN_ID");
  const auto side_by_side = eval_nav(dir / "part1_jobs", "1/2", "2");
  ASSERT_EQ(side_by_side.exit_code, 0) << side_by_side.output;
  EXPECT_EQ(records_without_timing(dir / "part1_jobs" / "val_random.jsonl"), records_without_timing(dir / "part1" / "val_random.jsonl"));
  const std::string dafctl = std::string(DAF_BIN_DIR) + "/dafctl";
  // Merged with part 0: a part made side by side is a part like any other.
  const auto m = daf::test::run_process({dafctl, "merge", "--out", (dir / "merged").string(), (dir / "part1_jobs").string(), (dir / "part0").string()}, 60);
  ASSERT_EQ(m.exit_code, 0) << m.output;
  std::ifstream whole_in(dir / "whole" / "evaluation.json"), merged_in(dir / "merged" / "evaluation.json");
  const auto whole = nlohmann::json::parse(whole_in).at("splits").at("val").at("random");
  const auto merged = nlohmann::json::parse(merged_in).at("splits").at("val").at("random");
  for (const char* k : {"sr", "spl", "sna", "spl_toolkit", "sna_toolkit", "episodes", "timeouts", "wrong_claims", "episodes_without_claim",
                        "failures", "failures_claims_exhausted", "failures_claim_was_possible"})
    EXPECT_EQ(merged.at(k), whole.at(k)) << k;
  // The fusion counts are what eval-nav saw live: equal when neither run
  // missed an episode's last candidates (a loaded machine can: nav_commands.cpp).
  if (merged.at("fusion_episodes_missed") == 0 && whole.at("fusion_episodes_missed") == 0) {
    for (const char* k : {"objects_seen_within_2m", "objects_with_candidate_within_2m", "objects_with_top1_within_2m"})
      EXPECT_EQ(merged.at(k), whole.at(k)) << k;
  }
  EXPECT_EQ(records_without_timing(dir / "merged" / "val_random.jsonl"), records_without_timing(dir / "whole" / "val_random.jsonl"));
  // The step's clock is remade from the parts' samples (SPLIT_VARIANT.live.json): every step of both.
  auto steps_of = [](const fs::path& part) {
    std::ifstream in(part / "evaluation.json");
    return nlohmann::json::parse(in).at("splits").at("val").at("random").at("step_clock").at("steps").get<std::size_t>();
  };
  EXPECT_EQ(merged.at("step_clock").at("steps").get<std::size_t>(), steps_of(dir / "part0") + steps_of(dir / "part1_jobs"));
  EXPECT_GT(steps_of(dir / "part1_jobs"), 0u);

  auto refused = [&](const std::vector<std::string>& parts, const std::string& why) {
    std::vector<std::string> argv{dafctl, "merge", "--out", (dir / "refused").string()};
    argv.insert(argv.end(), parts.begin(), parts.end());
    const auto r = daf::test::run_process(argv, 60);
    EXPECT_EQ(r.exit_code, 2) << why;
    EXPECT_NE(r.output.find(why), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir / "refused")) << why;
  };
  refused({(dir / "part0").string()}, "shard 1/2 is missing");
  refused({(dir / "part0").string(), (dir / "part0").string()}, "shard 0/2 is given twice");
  // A part of another seed: part 1's settings, edited.
  fs::copy(dir / "part1", dir / "seed9");
  std::ifstream e_in(dir / "seed9" / "evaluation.json");
  auto e = nlohmann::json::parse(e_in);
  e["seed"] = 9;
  std::ofstream(dir / "seed9" / "evaluation.json") << e.dump();
  refused({(dir / "part0").string(), (dir / "seed9").string()}, "was evaluated with other settings");
  // A part short of an episode: part 0's records without their last line.
  fs::copy(dir / "part0", dir / "short");
  auto lines = records_without_timing(dir / "part0" / "val_random.jsonl");
  lines.pop_back();
  std::ofstream short_out(dir / "short" / "val_random.jsonl");
  for (const auto& r : lines) short_out << r.dump() << "\n";
  short_out.close();
  refused({(dir / "short").string(), (dir / "part1").string()}, "holds 1 of its shard's 2 episodes");
  fs::remove_all(dir);
}

}  // namespace
