// MCAP recordings against readers no one here wrote: dafctl record
// --format mcap captures the probe source's numbered messages, then
// @mcap/core (Foxglove's MCAP library, from Node.js) reads the file with its
// streaming and its indexed reader, CRCs checked, and decodes every message
// with the OMG IDL schema inside the file (@foxglove/omgidl-parser and
// -serialization), checking each against the probe's formulas
// (tests/node/check_mcap.mjs). Then dafctl play publishes the MCAP file
// again and the probe sink checks that every message arrived intact.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "support/process.hpp"
#include "support/test_domain.hpp"

namespace {

namespace fs = std::filesystem;
using daf::test::run_process;
using daf::test::read_text;
using daf::test::spawn_process;

const std::string kBin = DAF_BIN_DIR;
const std::string kNodeTests = std::string(DAF_SOURCE_DIR) + "/tests/node";

TEST(McapRecording, ReadBackByMcapCoreWithItsSchemasAndPlayedAgainIntact) {
  const auto options = daf::test::isolated_options();  // exports DAF_DOMAIN_ID and DAF_TOPIC_PREFIX
  const std::string prefix = options.topic_prefix;
  const fs::path dir = fs::temp_directory_path() / ("mcap_recording_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string file = (dir / "probe.mcap").string();
  const fs::path log = dir / "record.log";
  const std::vector<std::string> counts = {"frames=20", "frame_width=64", "frame_height=48", "poses=100", "audio=2", "audio_frames=4410"};

  // 1. Record the probe source's three streams (the source waits for the recorder's readers).
  const int recorder = spawn_process("/bin/sh", {"-c", "exec '" + kBin + "/dafctl' record --format mcap --out '" + file + "' --topics '" +
                                                           prefix + "frames," + prefix + "poses," + prefix + "audio' --wait 60 > '" +
                                                           log.string() + "' 2>&1"});
  std::string source = "exec '" + kBin + "/daf_probe_source' --set rate_hz=200 --set start_delay=1";
  for (const auto& c : counts) source += " --set " + c;
  const int source_pid = spawn_process("/bin/sh", {"-c", source + " > '" + (dir / "source.log").string() + "' 2>&1"});
  // The source stays up after its last message; it says when that was sent and acknowledged.
  for (int i = 0; i < 900 && read_text(dir / "source.log").find("published 20 frames") == std::string::npos; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ASSERT_NE(read_text(dir / "source.log").find("published 20 frames"), std::string::npos) << read_text(dir / "source.log");
  daf::test::signal_and_wait(source_pid, SIGINT);
  ASSERT_EQ(daf::test::signal_and_wait(recorder, SIGINT), 0) << read_text(log);
  const auto rec = read_text(log);
  ASSERT_NE(rec.find(prefix + "frames: 20 messages"), std::string::npos) << rec;
  ASSERT_NE(rec.find(prefix + "poses: 100 messages"), std::string::npos) << rec;
  ASSERT_NE(rec.find(prefix + "audio: 2 messages"), std::string::npos) << rec;

  // 2. Foxglove's reader, from Node.js.
  const auto check = run_process({"/usr/bin/node", kNodeTests + "/check_mcap.mjs", file, "--expect", "frames=20,poses=100,audio=2"}, 120);
  EXPECT_EQ(check.exit_code, 0) << check.output;
  EXPECT_NE(check.output.find("mcap ok: 122 messages on 3 channels"), std::string::npos) << check.output;

  // 3. Played again from the MCAP file, to the probe sink, which checks every byte.
  std::vector<std::string> sink = {kBin + "/daf_probe_sink", "--set", "timeout=60", "--set", "report=" + (dir / "sink.json").string()};
  for (const auto& c : {"frames=20", "poses=100", "audio=2"}) sink.insert(sink.end(), {"--set", c});
  const int sink_pid = spawn_process(sink[0], std::vector<std::string>(sink.begin() + 1, sink.end()));
  const auto play = run_process({kBin + "/dafctl", "play", file, "--rate", "5", "--wait", "30"}, 120);
  EXPECT_EQ(play.exit_code, 0) << play.output;
  EXPECT_NE(play.output.find("played 122 messages from " + file), std::string::npos) << play.output;
  EXPECT_EQ(daf::test::signal_and_wait(sink_pid, 0), 0) << read_text(dir / "sink.json");  // signal 0: only wait, the sink ends itself
  const auto report = nlohmann::json::parse(read_text(dir / "sink.json"));
  EXPECT_TRUE(report.at("ok").get<bool>()) << report.dump(2);
  fs::remove_all(dir);
}

}  // namespace
