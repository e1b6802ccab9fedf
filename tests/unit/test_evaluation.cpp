// An evaluation's figures from hand-written episode records, counted by
// hand: the failure breakdown (timeouts, claims spent, a step where a claim
// would have succeeded) and the claims; the live figures (the step's clock,
// the first belief) from hand-written samples, and remade by a merge.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "daf/sim/episode.hpp"
#include "evaluation.hpp"

namespace daf::dafctl {
namespace {

// One record as eval-nav writes it: the trial's objects with the target first.
nlohmann::json record(bool success, const std::string& reason, std::vector<bool> claims, std::size_t target_pixels,
                      std::size_t other_pixels) {
  nlohmann::json found = nlohmann::json::array();
  for (const bool c : claims) found.push_back({{"success", c}, {"distance", 1.0}, {"target_pixels", 0}});
  return {{"outcome",
           {{"success", success}, {"reason", reason}, {"spl", success ? 0.5 : 0.0}, {"sna", success ? 0.5 : 0.0},
            {"spl_toolkit", success ? 0.5 : 0.0}, {"sna_toolkit", success ? 0.5 : 0.0}}},
          {"found_claims", found},
          {"objects", {{{"category", 3}, {"close_view_pixels", target_pixels}}, {{"category", 5}, {"close_view_pixels", other_pixels}}}},
          {"wall_seconds", 2.0}};
}

TEST(Evaluation, FailuresAreBrokenDownByHowTheyEndedAndWhetherAClaimCouldHaveWon) {
  const std::vector<nlohmann::json> records{
      record(true, "found", {false, true}, 300, 0),            // found at the second claim
      record(false, "claims_exhausted", {false, false}, 60, 0),  // both claims wrong, the target once in reach and in view
      record(false, "claims_exhausted", {false, false}, 1, 0),   // the same with a single pixel: a claim there would have won
      record(false, "max_steps", {}, 0, 400),                   // a timeout: another object in view close, never the target
  };
  const auto f = summarise_variant(records, {}, 8.0, "r.jsonl");
  EXPECT_DOUBLE_EQ(f.at("sr").get<double>(), 0.25);
  EXPECT_EQ(f.at("failures"), 3);
  EXPECT_EQ(f.at("failures_claims_exhausted"), 2);
  EXPECT_EQ(f.at("timeouts"), 1);
  EXPECT_EQ(f.at("failures_claim_was_possible"), 2);
  EXPECT_EQ(f.at("wrong_claims"), 5);
  EXPECT_EQ(f.at("episodes_without_claim"), 1);
  EXPECT_DOUBLE_EQ(f.at("seconds_per_full_episode").get<double>(), 2.0);
  EXPECT_EQ(f.at("failures_seen_small_within_2m"), 1);  // the single pixel
}

// The agent's claim records joined by episode and step: a look-alike at (4,
// 1) claimed with the target 2.5 m away at (1, 1), then a view claim that
// put the object at (1.3, 1.4) with the target 1.5 m away. By hand: the
// estimate's errors 3.0 and 0.5 m, the nearest objects the look-alike (0.1
// m) and the target; one claim of two beyond reach, one on another object.
TEST(Evaluation, TheAgentsClaimsJoinTheRecordsAndTheFarOnesAreCounted) {
  nlohmann::json r = {{"episode_id", 7},
                      {"found_claims", {{{"step", 3}, {"success", false}, {"distance", 2.5}, {"target_pixels", 0}},
                                        {{"step", 9}, {"success", true}, {"distance", 1.5}, {"target_pixels", 40}}}},
                      {"objects", {{{"category", 3}, {"position", {1.0, 1.0}}, {"close_view_pixels", 40}},
                                   {{"category", 3}, {"position", {4.0, 1.1}}, {"close_view_pixels", 90}}}},
                      {"outcome", {{"success", true}, {"reason", "found"}, {"spl", 0.5}, {"sna", 0.5}, {"spl_toolkit", 0.5}, {"sna_toolkit", 0.5}}}};
  const auto file = (std::filesystem::temp_directory_path() / ("claims_" + std::to_string(getpid()) + ".jsonl")).string();
  {
    std::ofstream out(file);
    out << R"({"episode_id": 7, "step": 3, "kind": "candidate", "position": [4.0, 1.0], "probability": 0.4})" << "\n"
        << R"({"episode_id": 8, "step": 3, "kind": "view", "position": [9.0, 9.0], "probability": 0.3})" << "\n"
        << R"({"episode_id": 7, "step": 9, "kind": "view", "position": [1.3, 1.4], "probability": 0.3})" << "\n";
  }
  std::vector<nlohmann::json> records{r};
  join_claim_records(records, file);
  std::filesystem::remove(file);
  const auto& claims = records[0]["found_claims"];
  EXPECT_EQ(claims[0]["agent"]["kind"], "candidate");
  EXPECT_NEAR(claims[0]["estimate_error"].get<double>(), 3.0, 1e-12);
  EXPECT_EQ(claims[0]["claimed_object"]["index"], 1);
  EXPECT_NEAR(claims[0]["claimed_object"]["distance"].get<double>(), 0.1, 1e-12);
  EXPECT_NEAR(claims[1]["estimate_error"].get<double>(), 0.5, 1e-12);
  EXPECT_EQ(claims[1]["claimed_object"]["index"], 0);
  const auto f = summarise_variant(records, {}, 1.0, "r.jsonl");
  EXPECT_EQ(f.at("claims"), 2);
  EXPECT_EQ(f.at("claims_beyond_reach"), 1);
  EXPECT_DOUBLE_EQ(f.at("claims_beyond_reach_share").get<double>(), 0.5);
  EXPECT_EQ(f.at("claims_on_other_object"), 1);
  EXPECT_EQ(f.at("claims_by_kind")["view"], 1);
  // No claim records (an agent without them): nothing joined, nothing thrown.
  std::vector<nlohmann::json> bare{r};
  join_claim_records(bare, file + ".none");
  EXPECT_FALSE(bare[0]["found_claims"][0].contains("agent"));
}

// A part's samples: steps of 10 and 30 ms and two first beliefs; the other
// part's: a step of 20 ms and one. Upper medians by hand: the step 20 ms;
// mass within 1 m of the found episodes (0.4, 0.6) 0.6, of the failed one
// 0.01, which is also a failure under 0.05.
nlohmann::json live(std::vector<double> steps, nlohmann::json beliefs) {
  return {{"steps", {{"step_ms", steps}, {"frame_to_maps_ms", steps}, {"maps_to_action_ms", steps}, {"action_to_next_frame_ms", steps}}},
          {"start_belief", beliefs}};
}

nlohmann::json belief(std::uint64_t id, bool found, double mass) {
  return {{"episode_id", id}, {"found", found}, {"mass_within_1m", mass}, {"mass_below_target", mass / 2}};
}

TEST(Evaluation, LiveFiguresAreTheSamplesMediansAndAMergeRemakesThemFromTheParts) {
  namespace fs = std::filesystem;
  const std::uint64_t seed = 5;
  const auto id = [&](std::size_t k) { return sim::episode_id_of(seed, k); };
  const auto a = live({10, 30}, {belief(id(0), true, 0.6), belief(id(2), false, 0.01)});
  const auto b = live({20}, {belief(id(1), true, 0.4)});
  const fs::path dir = fs::temp_directory_path() / ("live_figures_" + std::to_string(getpid()));
  fs::remove_all(dir);
  std::vector<std::string> parts;
  for (const auto& [name, shard, samples, episodes] : {std::tuple{"p0", "0/2", a, std::vector<std::size_t>{0, 2}},
                                                       std::tuple{"p1", "1/2", b, std::vector<std::size_t>{1}}}) {
    const auto part = dir / name;
    fs::create_directories(part);
    std::vector<nlohmann::json> records;
    std::ofstream out(part / "val_full.jsonl");
    for (const auto k : episodes) {
      records.push_back(record(k != 2, k != 2 ? "found" : "max_steps", {}, 0, 0));
      records.back()["episode_id"] = id(k);
      out << records.back().dump() << "\n";
    }
    auto figures = summarise_variant(records, {}, 1.0, "val_full.jsonl");
    add_live_figures(figures, samples);
    std::ofstream(part / "val_full.live.json") << samples.dump();
    std::ofstream(part / "evaluation.json") << nlohmann::json{{"splits", {{"val", {{"full", figures}}}}}, {"episodes", 3}, {"seed", seed},
                                                              {"shard", shard}}.dump();
    parts.push_back(part.string());
  }
  const auto merged = merge_evaluations(parts, (dir / "merged").string()).at("splits").at("val").at("full");
  const auto& clock = merged.at("step_clock");
  EXPECT_EQ(clock.at("steps"), 3);
  EXPECT_DOUBLE_EQ(clock.at("step_ms").get<double>(), 20);
  EXPECT_DOUBLE_EQ(clock.at("action_to_next_frame_ms").get<double>(), 20);
  const auto& start = merged.at("start_belief");
  EXPECT_EQ(start.at("found"), 2);
  EXPECT_EQ(start.at("failed"), 1);
  EXPECT_DOUBLE_EQ(start.at("mass_within_1m_median_found").get<double>(), 0.6);
  EXPECT_DOUBLE_EQ(start.at("mass_within_1m_median_failed").get<double>(), 0.01);
  EXPECT_DOUBLE_EQ(start.at("mass_below_target_median_found").get<double>(), 0.3);
  EXPECT_EQ(start.at("failed_with_under_0.05_within_1m"), 1);
  // The joined samples are written beside the merged records, beliefs in episode order.
  std::ifstream joined_in(dir / "merged" / "val_full.live.json");
  const auto joined = nlohmann::json::parse(joined_in);
  EXPECT_EQ(joined.at("start_belief").size(), 3u);
  EXPECT_EQ(joined.at("start_belief")[0].at("episode_id"), id(0));
  EXPECT_EQ(joined.at("start_belief")[1].at("episode_id"), id(1));
  // The parts' seconds (1 each): machine time summed, or side by side the longest.
  EXPECT_DOUBLE_EQ(merged.at("seconds").get<double>(), 2.0);
  const auto at_once = merge_evaluations(parts, (dir / "side_by_side").string(), {}, true).at("splits").at("val").at("full");
  EXPECT_DOUBLE_EQ(at_once.at("seconds").get<double>(), 1.0);
  // A live file that is not one is named, and nothing is written.
  std::ofstream(dir / "p1" / "val_full.live.json") << "{\"steps\": ";
  EXPECT_THROW(
      {
        try {
          merge_evaluations(parts, (dir / "bad").string());
        } catch (const std::exception& e) {
          EXPECT_NE(std::string(e.what()).find("val_full.live.json"), std::string::npos) << e.what();
          throw;
        }
      },
      std::exception);
  EXPECT_FALSE(fs::exists(dir / "bad"));
  // A part's own figures: its medians alone.
  nlohmann::json one;
  add_live_figures(one, a);
  EXPECT_DOUBLE_EQ(one.at("step_clock").at("step_ms").get<double>(), 30);  // the upper median of 10 and 30
  nlohmann::json none;
  add_live_figures(none, live({}, nlohmann::json::array()));
  EXPECT_FALSE(none.contains("start_belief"));  // no belief search, no figure
  EXPECT_EQ(none.at("step_clock").at("steps"), 0);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace daf::dafctl
