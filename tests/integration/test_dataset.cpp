// dafctl dataset: complete, deterministic, resumable after a kill, drawing
// each split from its own rooms, and made in shards that merge into the
// unsharded run.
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

TEST(Dataset, FourShardsMergedEqualTheUnshardedRun) {
  const std::string dir = ::testing::TempDir() + "/ds_shards";
  fs::remove_all(dir);
  const std::string whole = dir + "/whole", merged = dir + "/merged";
  const auto run = daf::test::run_process({kDafctl, "dataset", "--config", kConfig, "--out", whole, "--count", "18"}, 300);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  std::vector<std::string> parts;
  for (int k = 0; k < 4; ++k) {
    parts.push_back(dir + "/part" + std::to_string(k));
    const auto p = daf::test::run_process(
        {kDafctl, "dataset", "--config", kConfig, "--out", parts.back(), "--count", "18", "--shard", std::to_string(k) + "/4", "--jobs", "1"}, 300);
    ASSERT_EQ(p.exit_code, 0) << p.output;
    EXPECT_EQ(read_index(parts.back()).size(), k < 2 ? 5u : 4u);  // k, k + 4, ... below 18
  }
  // Bad merges name what is wrong and write nothing.
  const auto missing = daf::test::run_process({kDafctl, "merge", "--out", merged, parts[0], parts[1], parts[3]}, 60);
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.output.find("shard 2/4 is missing"), std::string::npos) << missing.output;
  const auto twice = daf::test::run_process({kDafctl, "merge", "--out", merged, parts[0], parts[1], parts[2], parts[2]}, 60);
  EXPECT_NE(twice.output.find("shard 2/4 is given twice"), std::string::npos) << twice.output;
  const auto whole_part = daf::test::run_process({kDafctl, "merge", "--out", merged, whole}, 60);
  EXPECT_NE(whole_part.output.find("not a shard"), std::string::npos) << whole_part.output;
  EXPECT_FALSE(fs::exists(merged));

  const auto ok = daf::test::run_process({kDafctl, "merge", "--out", merged, parts[2], parts[0], parts[3], parts[1]}, 60);
  ASSERT_EQ(ok.exit_code, 0) << ok.output;
  const auto iw = read_index(whole), im = read_index(merged);
  ASSERT_EQ(im.size(), 18u);
  for (const auto& [k, line] : iw) {
    EXPECT_EQ(line.dump(), im.at(k).dump()) << k;
    EXPECT_EQ(bytes(whole + "/" + line["wav"].get<std::string>()), bytes(merged + "/" + line["wav"].get<std::string>())) << k;
  }
  EXPECT_EQ(bytes(whole + "/dataset.json"), bytes(merged + "/dataset.json"));
  const auto again = daf::test::run_process({kDafctl, "merge", "--out", merged, parts[0], parts[1], parts[2], parts[3]}, 60);
  EXPECT_NE(again.output.find("already holds a dataset"), std::string::npos) << again.output;
}

TEST(Dataset, BadShardsAndPartsOfAnotherSeedAreRefused) {
  const std::string dir = ::testing::TempDir() + "/ds_bad_shards";
  fs::remove_all(dir);
  for (const char* spec : {"4/4", "0/0", "1", "a/2", "-1/3"}) {
    const auto r = daf::test::run_process({kDafctl, "dataset", "--config", kConfig, "--out", dir + "/x", "--count", "4", "--shard", spec}, 60);
    EXPECT_EQ(r.exit_code, 2) << spec;
    EXPECT_NE(r.output.find(std::string("--shard ") + spec), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir + "/x/index.jsonl")) << spec;
  }
  const auto a = daf::test::run_process({kDafctl, "dataset", "--config", kConfig, "--out", dir + "/a", "--count", "4", "--shard", "0/2"}, 120);
  const auto b = daf::test::run_process({kDafctl, "dataset", "--config", kConfig, "--out", dir + "/b", "--count", "4", "--shard", "1/2", "--seed", "9"}, 120);
  ASSERT_EQ(a.exit_code, 0) << a.output;
  ASSERT_EQ(b.exit_code, 0) << b.output;
  const auto m = daf::test::run_process({kDafctl, "merge", "--out", dir + "/m", dir + "/a", dir + "/b"}, 60);
  EXPECT_EQ(m.exit_code, 2);
  EXPECT_NE(m.output.find("was made with another seed"), std::string::npos) << m.output;
  EXPECT_FALSE(fs::exists(dir + "/m"));
}

}  // namespace
