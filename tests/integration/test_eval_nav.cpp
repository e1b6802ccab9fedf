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
  for (const char* k : {"timeouts", "wrong_claims", "seconds_per_full_episode"}) EXPECT_TRUE(full.contains(k)) << k;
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

}  // namespace
