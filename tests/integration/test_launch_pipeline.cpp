// Multi-process integration through `dafctl launch`: three component
// processes (source -> relay -> sink) move 1,000 frames of 1.12 MB and 10,000
// small poses on reliable QoS; the sink checks every byte and the order.
// Afterwards no process and no shared-memory file of ours may remain.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

#include "support/process.hpp"
#include "support/test_domain.hpp"

namespace {

const std::string kBin = DAF_BIN_DIR;

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(LaunchPipeline, LargeAndSmallMessagesArriveCompleteAndInOrder) {
  const auto options = daf::test::isolated_options();
  const std::string report = ::testing::TempDir() + "/probe_report_" + std::to_string(options.domain_id) + ".json";
  const std::string launch = write_file("pipeline_" + std::to_string(options.domain_id) + ".yaml", R"(
components:
  - name: sink
    executable: daf_probe_sink
    params: {frames: 1000, poses: 10000, audio: 2, timeout: 240, report: )" + report + R"(}
    remap: {frames: hop2/frames, poses: hop2/poses, audio: hop2/audio}
    inputs: [frames, poses, audio]
    outputs: []
    shutdown_on_exit: true
  - name: relay
    executable: daf_probe_relay
    remap: {frames_in: hop1/frames, poses_in: hop1/poses, audio_in: hop1/audio,
            frames_out: hop2/frames, poses_out: hop2/poses, audio_out: hop2/audio}
    inputs: [frames_in, poses_in, audio_in]
    outputs: [frames_out, poses_out, audio_out]
  - name: source
    executable: daf_probe_source
    params: {frames: 1000, frame_width: 400, frame_height: 400, poses: 10000, audio: 2, rate_hz: 0}
    remap: {frames: hop1/frames, poses: hop1/poses, audio: hop1/audio}
)");
  const double start = daf::test::now_epoch_s();
  const auto run = daf::test::run_process({kBin + "/dafctl", "launch", launch}, 300);
  ASSERT_EQ(run.exit_code, 0) << run.output;

  std::ifstream in(report);
  ASSERT_TRUE(in) << "no report; launch output:\n" << run.output;
  const auto r = nlohmann::json::parse(in);
  EXPECT_TRUE(r["ok"].get<bool>()) << r.dump(2);
  EXPECT_EQ(r["frames"]["received"], 1000);
  EXPECT_EQ(r["frames"]["bytes"], 1000ull * (400 * 400 * 3 + 400 * 400 * 4));
  EXPECT_EQ(r["poses"]["received"], 10000);
  EXPECT_EQ(r["audio"]["received"], 2);
  for (const char* s : {"frames", "poses", "audio"}) EXPECT_TRUE(r[s]["in_order_and_intact"].get<bool>()) << s;

  EXPECT_TRUE(daf::test::processes_with_env("DAF_TOPIC_PREFIX=" + options.topic_prefix).empty())
      << "a component process outlived the launch";
  const auto leaked = daf::test::leaked_shm_files(start);
  EXPECT_TRUE(leaked.empty()) << "leaked shared-memory file: " << leaked.front();
}

TEST(LaunchPipeline, BadLaunchFileIsOneClearErrorAndStartsNothing) {
  const auto options = daf::test::isolated_options();
  const auto launch = write_file("bad_" + std::to_string(options.domain_id) + ".yaml", R"(
components:
  - name: sink
    executable: daf_probe_sink
  - name: ghost
    executable: daf_no_such_component
)");
  const auto run = daf::test::run_process({kBin + "/dafctl", "launch", launch}, 30);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.output, "dafctl: " + launch + ": components[1].executable: 'daf_no_such_component' not found in " +
                            kBin + " or PATH\n");
  EXPECT_TRUE(daf::test::processes_with_env("DAF_TOPIC_PREFIX=" + options.topic_prefix).empty());

  const auto mistyped = write_file("mistyped_" + std::to_string(options.domain_id) + ".yaml",
                                   "components:\n  - name: s\n    executable: daf_probe_sink\n    restrat: never\n");
  const auto run2 = daf::test::run_process({kBin + "/dafctl", "launch", mistyped}, 30);
  EXPECT_EQ(run2.exit_code, 2);
  EXPECT_NE(run2.output.find(mistyped + ": components[0].restrat: unknown key"), std::string::npos) << run2.output;
}

TEST(LaunchPipeline, ComponentRejectsMistypedConfigKeyAndBadDomain) {
  const auto options = daf::test::isolated_options();
  auto run = daf::test::run_process({kBin + "/daf_probe_source", "--set", "fraems=3"}, 30);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("--set: fraems: unknown key"), std::string::npos) << run.output;
  run = daf::test::run_process({kBin + "/daf_probe_sink"}, 30, {"DAF_DOMAIN_ID=999"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("DAF_DOMAIN_ID: domain id '999' is not an integer in 0..232"), std::string::npos)
      << run.output;
}

}  // namespace

// A launch file's declared roles are checked by the process itself: the
// probe source has outputs frames, poses and audio; a file that declares
// others stops the launch with an error naming each difference. The
// shipped launch files' graphs come from the same declarations.
TEST(LaunchPipeline, ADeclarationThatIsNotTheProcesssIsANamedError) {
  const auto options = daf::test::isolated_options();
  const std::string launch = write_file("wrong_roles_" + std::to_string(options.domain_id) + ".yaml", R"(
components:
  - name: source
    executable: daf_probe_source
    params: {frames: 1, poses: 1, audio: 1, rate_hz: 0, wait_timeout: 1}   # its worker waits that long for readers
    inputs: []
    outputs: [frames, poses, sound]
)");
  const auto run = daf::test::run_process({kBin + "/dafctl", "launch", launch}, 60);
  EXPECT_NE(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("source: the launch file declares outputs [frames, poses, sound], the process has "
                            "[audio, frames, poses]; 'sound' is declared but the process has no such output; "
                            "'audio' is an output the launch file does not declare"),
            std::string::npos)
      << run.output;
}

TEST(LaunchPipeline, TheShippedStackDrawsItsGraphWithoutStartingAnything) {
  const auto run = daf::test::run_process(
      {kBin + "/dafctl", "launch", DAF_SOURCE_DIR "/config/launch/find_fallen.yaml", "--graph"}, 30);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  // Hand-read from the file: the simulator's frames go to the mapper, whose maps go to the agent,
  // whose actions go back; the modular predictor's loss map has no reader.
  for (const char* row : {"ff/rgbd", "ff/action", "ff/occupancy", "ff/modular/loss_map", "ff/modular_inference"})
    EXPECT_NE(run.output.find(row), std::string::npos) << row << "\n" << run.output;
  const auto line_of = [&](const std::string& topic) {
    const auto at = run.output.find("\n" + topic + " ");
    return at == std::string::npos ? std::string() : run.output.substr(at + 1, run.output.find('\n', at + 1) - at - 1);
  };
  EXPECT_NE(line_of("ff/rgbd").find("sim_bridge"), std::string::npos) << run.output;
  EXPECT_NE(line_of("ff/rgbd").find("vision_mapper"), std::string::npos) << run.output;
  EXPECT_NE(line_of("ff/action").find("agent"), std::string::npos) << run.output;
  EXPECT_NE(line_of("ff/modular/loss_map").find("(nobody)"), std::string::npos) << run.output;
  EXPECT_EQ(run.output.find("not drawn"), std::string::npos) << "every component declares its roles\n" << run.output;
  EXPECT_EQ(run.output.find("[launch] started"), std::string::npos) << "--graph starts nothing\n" << run.output;
}

// The README's launch command as a newcomer runs it, from a fresh checkout:
// a working folder holding only what a clone holds (config/, models/), no
// results/ folder yet. The stack must start (every process passing the check
// of its declared roles), make the records' folder and play its 3 episodes
// (about 10 s on the 2-core machine; stopped with SIGINT after 40 s if not).
TEST(LaunchPipeline, TheDocumentedStackRunsFromAFreshCheckout) {
  const auto options = daf::test::isolated_options();
  const std::string dir = ::testing::TempDir() + "/fresh_checkout_" + std::to_string(options.domain_id);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  for (const char* part : {"config", "models"})
    std::filesystem::create_directory_symlink(std::string(DAF_SOURCE_DIR) + "/" + part, dir + "/" + part);
  // SIGINT after 40 s: the launch stops its stack as Ctrl-C would.
  const auto run = daf::test::run_process(
      {"/bin/sh", "-c", "cd '" + dir + "' && exec timeout -s INT 40 '" + kBin + "/dafctl' --domain " +
                            std::to_string(options.domain_id) + " --prefix " + options.topic_prefix +
                            " launch config/launch/find_fallen.yaml"},
      120);
  EXPECT_EQ(run.output.find("cannot write"), std::string::npos) << run.output;
  EXPECT_EQ(run.output.find("it is required, stopping the launch"), std::string::npos) << run.output;
  EXPECT_EQ(run.output.find("the launch file declares"), std::string::npos) << run.output;
  EXPECT_EQ(run.exit_code, 0) << run.output;
  std::ifstream records(dir + "/results/find_fallen/episodes.jsonl");
  int lines = 0;
  for (std::string line; std::getline(records, line);) ++lines;
  EXPECT_EQ(lines, 3) << run.output;
  EXPECT_NE(run.output.find("[agent]"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("first view mapped"), std::string::npos) << "the stack never played a step\n" << run.output;
  EXPECT_TRUE(daf::test::processes_with_env("DAF_TOPIC_PREFIX=" + options.topic_prefix).empty())
      << "a component process outlived the launch";
  std::filesystem::remove_all(dir);
}
