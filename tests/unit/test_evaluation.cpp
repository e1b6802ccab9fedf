// An evaluation's figures from hand-written episode records, counted by
// hand: the failure breakdown (timeouts, claims spent, a step where a claim
// would have succeeded) and the claims.
#include <gtest/gtest.h>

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
}

}  // namespace
}  // namespace daf::dafctl
