// dafctl eval-sound end to end on a small dataset and tiny models trained by
// dafctl train: every method of the table, the belief columns, ablations of
// every generator target (an STFT target has no loss map, so its belief is
// its encoder's), and the table's position errors recomputed from the
// predictions file it wrote.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "support/process.hpp"

namespace {

namespace fs = std::filesystem;
const std::string kDafctl = std::string(DAF_BIN_DIR) + "/dafctl";
const std::string kSource = DAF_SOURCE_DIR;

// A model small enough to train in seconds; the input and the grid stay the shipped ones.
std::vector<std::string> train(const std::string& data, const std::string& out, std::vector<std::string> extra) {
  std::vector<std::string> argv{kDafctl, "train", "--config", kSource + "/config/train/daf.yaml", "--data", data,
                                "--out", out, "--set", "epochs=2", "--set", "model.encoder_channels=[4,8,8,8]",
                                "--set", "model.encoder_hidden=16", "--set", "model.generator_width=16",
                                "--set", "threads=1", "--set", "batch_size=16"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return argv;
}

TEST(EvalSound, EveryMethodAndAblationIsScoredAndThePredictionsAgreeWithTheTable) {
  const std::string dir = ::testing::TempDir() + "/eval_sound";
  fs::remove_all(dir);
  const std::string data = dir + "/data";
  const auto ds = daf::test::run_process(
      {kDafctl, "dataset", "--config", kSource + "/config/dataset/default.yaml", "--out", data, "--count", "64"}, 300);
  ASSERT_EQ(ds.exit_code, 0) << ds.output;
  std::size_t test_sounds = 0;
  {
    std::ifstream in(data + "/index.jsonl");
    for (std::string line; std::getline(in, line);) test_sounds += nlohmann::json::parse(line).at("split") == "test";
  }
  ASSERT_GT(test_sounds, 0u);

  for (const auto& argv : {train(data, dir + "/daf", {}),
                           train(data, dir + "/modular_predictor",
                                 {"--set", "model.generator=false", "--set", "model.target=psd"}),
                           train(data, dir + "/stft", {"--set", "model.target=stft", "--set", "model.range_cue_bands=0"})}) {
    const auto r = daf::test::run_process(argv, 300);
    ASSERT_EQ(r.exit_code, 0) << argv[7] << ":\n" << r.output;
  }

  const std::string json = dir + "/eval.json", predictions = dir + "/predictions.jsonl";
  const auto ev = daf::test::run_process({kDafctl, "eval-sound", "--model", dir + "/daf", "--data", data, "--json", json,
                                          "--predictions", predictions, "--ablation", "stft=" + dir + "/stft",
                                          "--inversion-count", "2", "--threads", "1"},
                                         300);
  ASSERT_EQ(ev.exit_code, 0) << ev.output;
  nlohmann::json j;
  std::ifstream(json) >> j;

  const auto& test = j.at("splits").at("test");
  for (const char* method : {"modular_predictor", "modular_posterior", "daf", "daf_posterior", "daf_encoder_posterior",
                             "daf_refined", "daf_loss_map_minimum"})
    EXPECT_EQ(test.at(method).at("count").get<std::size_t>(), test_sounds) << method;
  EXPECT_EQ(test.at("gradient_inversion").at("count"), 2);
  for (const char* method : {"modular_predictor", "modular_posterior", "daf", "daf_posterior"}) {
    const auto& m = test.at(method);
    const double h50 = m.at("hpd50_coverage"), h90 = m.at("hpd90_coverage"), pct = m.at("true_cell_percentile_mean");
    EXPECT_LE(h50, h90) << method << ": the 90 % region holds the 50 % one";
    EXPECT_GE(h50, 0.0) << method;
    EXPECT_LE(h90, 1.0) << method;
    EXPECT_GE(pct, 0.0) << method;
    EXPECT_LE(pct, 1.0) << method;
    EXPECT_LE(m.at("off_map_count").get<std::size_t>(), test_sounds) << method;
    EXPECT_TRUE(std::isfinite(m.at("nll_true_cell").get<double>())) << method;
  }

  // The ablations: the reference publishes its posterior, the STFT target its encoder's belief.
  const auto& abl = j.at("ablations");
  EXPECT_EQ(abl.at("reference").at("belief").at("recipe"), "posterior");
  EXPECT_EQ(abl.at("stft").at("target"), "stft");
  EXPECT_EQ(abl.at("stft").at("belief").at("recipe"), "encoder");
  EXPECT_FALSE(abl.at("stft").contains("loss_map_count"));
  EXPECT_EQ(abl.at("stft").at("count").get<std::size_t>(), test_sounds);

  // Each method's mean error, recomputed from the estimates beside their truths.
  std::map<std::string, std::pair<double, int>> sums;
  std::ifstream in(predictions);
  for (std::string line; std::getline(in, line);) {
    const auto p = nlohmann::json::parse(line);
    const double dx = p["ego"][0].get<double>() - p["true_ego"][0].get<double>();
    const double dy = p["ego"][1].get<double>() - p["true_ego"][1].get<double>();
    auto& s = sums[p["method"].get<std::string>()];
    s.first += std::hypot(dx, dy);
    s.second += 1;
  }
  for (const char* method : {"modular_predictor", "modular_posterior", "daf", "daf_posterior", "gradient_inversion"}) {
    ASSERT_TRUE(sums.count(method)) << method;
    EXPECT_NEAR(sums[method].first / sums[method].second, test.at(method).at("position_error_mean_m").get<double>(), 1e-4)
        << method;
  }
  fs::remove_all(dir);
}

}  // namespace
