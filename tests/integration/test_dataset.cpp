// dafctl dataset: complete, deterministic, resumable after a kill, and
// drawing each split from its own rooms.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "support/process.hpp"

namespace {

namespace fs = std::filesystem;
const std::string kDafctl = std::string(DAF_BIN_DIR) + "/dafctl";
const std::string kConfig = std::string(DAF_SOURCE_DIR) + "/config/dataset/default.yaml";

std::map<std::size_t, nlohmann::json> read_index(const std::string& dir) {
  std::map<std::size_t, nlohmann::json> out;
  std::ifstream in(dir + "/index.jsonl");
  for (std::string line; std::getline(in, line);) {
    auto j = nlohmann::json::parse(line);
    EXPECT_EQ(out.count(j["index"].get<std::size_t>()), 0u) << "duplicate line for " << j["index"];
    out[j["index"].get<std::size_t>()] = j;
  }
  return out;
}

std::string bytes(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(Dataset, ResumesAfterAKillAndEqualsAnUninterruptedRun) {
  const std::string a = ::testing::TempDir() + "/ds_a", b = ::testing::TempDir() + "/ds_b";
  fs::remove_all(a);
  fs::remove_all(b);
  const auto full = daf::test::run_process({kDafctl, "dataset", "--config", kConfig, "--out", a, "--count", "32"}, 300);
  ASSERT_EQ(full.exit_code, 0) << full.output;

  // Interrupted: killed hard part-way, then a torn line as a crash would leave.
  const pid_t pid = fork();
  if (pid == 0) {
    execl(kDafctl.c_str(), kDafctl.c_str(), "dataset", "--config", kConfig.c_str(), "--out", b.c_str(), "--count", "32",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  for (int i = 0; i < 400 && read_index(b).size() < 8; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  const auto partial = read_index(b).size();
  EXPECT_GT(partial, 0u);
  EXPECT_LT(partial, 32u) << "the run finished before it was killed; the test proves nothing";
  std::ofstream(b + "/index.jsonl", std::ios::app) << "{\"index\": 31, \"spl";
  const auto resumed = daf::test::run_process({kDafctl, "dataset", "--config", kConfig, "--out", b, "--count", "32"}, 300);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("already there"), std::string::npos);

  const auto ia = read_index(a), ib = read_index(b);
  ASSERT_EQ(ia.size(), 32u);
  ASSERT_EQ(ib.size(), 32u);
  std::map<std::string, int> splits;
  for (const auto& [k, line] : ia) {
    EXPECT_EQ(line.dump(), ib.at(k).dump());
    EXPECT_EQ(bytes(a + "/" + line["wav"].get<std::string>()), bytes(b + "/" + line["wav"].get<std::string>())) << k;
    ++splits[line["split"]];
    const int room = line["room"]["index"];
    const std::string split = line["split"];
    if (split == "test") {
      EXPECT_GE(room, 28);
    }
    if (split == "train") {
      EXPECT_LT(room, 24);
    }
  }
  EXPECT_EQ(splits["train"], 24);
  EXPECT_EQ(splits["val"], 4);
  EXPECT_EQ(splits["test"], 4);
}

TEST(Dataset, SplitDrawsFromThatSplitsRoomsAndBadSplitIsAnError) {
  const std::string d = ::testing::TempDir() + "/ds_test";
  fs::remove_all(d);
  const auto run = daf::test::run_process({kDafctl, "dataset", "--config", kConfig, "--out", d, "--count", "6", "--split", "test"}, 120);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  for (const auto& [k, line] : read_index(d)) {
    EXPECT_EQ(line["split"], "test");
    EXPECT_GE(line["room"]["index"].get<int>(), 28);
  }
  const auto bad = daf::test::run_process({kDafctl, "dataset", "--config", kConfig, "--out", d, "--split", "holdout"}, 60);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("--split holdout: expected train, val or test"), std::string::npos) << bad.output;
}

}  // namespace
