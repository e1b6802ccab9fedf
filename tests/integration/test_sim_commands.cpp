// dafctl sim rir / impact as a user runs them: files written, metadata
// consistent with the audio, bad input one named error and no output file.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "daf/audio/wav.hpp"
#include "support/process.hpp"

namespace {

const std::string kDafctl = std::string(DAF_BIN_DIR) + "/dafctl";

std::string temp(const std::string& name) { return ::testing::TempDir() + "/" + name; }

TEST(SimCommands, ImpactWritesBinauralSoundAndMetadata) {
  const auto wav = temp("impact.wav"), meta = temp("impact.json");
  const auto run = daf::test::run_process({kDafctl, "sim", "impact", "--family", "study", "--seed", "11", "--out", wav,
                                           "--meta", meta}, 60);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const auto audio = daf::audio::read_wav(wav);
  EXPECT_EQ(audio.channels, 2);
  EXPECT_EQ(audio.sample_rate, 44100);
  const auto m = nlohmann::json::parse(std::ifstream(meta));
  EXPECT_EQ(m["room"]["family"], "study");
  EXPECT_EQ(m["room"]["id"], "study_11");
  EXPECT_NEAR(m["duration_s"].get<double>(), audio.frames() / 44100.0, 1e-9);
  EXPECT_GE(m["category"].get<int>(), 0);
  EXPECT_LT(m["category"].get<int>(), 30);
  const double ex = m["egocentric_position"][0], ey = m["egocentric_position"][1];
  const double gx = m["global_position"][0], gy = m["global_position"][1];
  const double ax = m["agent"]["x"], ay = m["agent"]["y"];
  EXPECT_NEAR(std::hypot(ex, ey), std::hypot(gx - ax, gy - ay), 1e-9);
  EXPECT_GE(std::hypot(ex, ey), 2.0);
  // The same seed writes the same bytes.
  const auto again = temp("impact2.wav");
  ASSERT_EQ(daf::test::run_process({kDafctl, "sim", "impact", "--family", "study", "--seed", "11", "--out", again}, 60).exit_code, 0);
  EXPECT_EQ(daf::audio::read_wav(again).samples, audio.samples);
}

TEST(SimCommands, BadInputIsANamedErrorAndLeavesNoFile) {
  const auto out = temp("never.wav");
  const auto in_the_way = temp("a_file");
  std::ofstream(in_the_way) << "not a folder";
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"sim", "rir", "--room", "5,0,3", "--absorption", "0.2", "--source", "1,1,1", "--listener", "2,2,2", "--out", out},
       "dafctl: room dimension W = 0 m must be a positive number\n"},
      {{"sim", "rir", "--room", "5,nan,3", "--absorption", "0.2", "--source", "1,1,1", "--listener", "2,2,2", "--out", out},
       "dafctl: --room 5,nan,3: 'nan' is not a finite number\n"},
      {{"sim", "rir", "--room", "5,4,3", "--absorption", "0.2", "--source", "1,1,1", "--listener", "2,5,2", "--out", out},
       "dafctl: listener (2, 5, 2) is not inside the room 5 x 4 x 3 m\n"},
      {{"sim", "rir", "--room", "5,4,3", "--absorption", "0.2", "--source", "1,1,1", "--listener", "2,2,2", "--binaural",
        "--sofa", "/nonexistent.sofa", "--out", out},
       "dafctl: /nonexistent.sofa: cannot read the SOFA HRTF file"},
      {{"sim", "impact", "--family", "garage", "--seed", "1", "--out", out}, "dafctl: --family garage: expected kitchen or study\n"},
      // An output's missing folder is made; a file in the way of it is a named error.
      {{"sim", "impact", "--family", "kitchen", "--seed", "1", "--out", in_the_way + "/x.wav"},
       "dafctl: " + in_the_way + "/x.wav: cannot create its folder"},
  };
  for (const auto& c : cases) {
    std::vector<std::string> argv{kDafctl};
    argv.insert(argv.end(), c.args.begin(), c.args.end());
    const auto run = daf::test::run_process(argv, 60);
    EXPECT_EQ(run.exit_code, 2) << run.output;
    EXPECT_EQ(run.output.rfind(c.message, 0), 0u) << "got: " << run.output;
    EXPECT_FALSE(std::filesystem::exists(out));
  }
}

}  // namespace
