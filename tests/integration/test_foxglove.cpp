// dafctl foxglove on a running stack, against clients no one here wrote
// (tests/node): a Node.js client on Foxglove's protocol library decodes the
// CDR channels with the advertised OMG IDL and the Foxglove views, checks
// them against the probe source's formulas and against each other, and
// sends garbage, hangs up mid-handshake and mid-frame, and stops reading
// (check_foxglove.mjs); then headless Chromium opens the web view and the
// screenshot's pixels must show the camera and the maps drawn
// (check_web_view.mjs). The bridge must count the slow client's drops and
// the bad messages, and end cleanly.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <thread>

#include "support/process.hpp"
#include "support/stack_yaml.hpp"
#include "support/test_domain.hpp"

namespace {

namespace fs = std::filesystem;
using daf::test::run_process;
using daf::test::read_text;
using daf::test::spawn_process;

const std::string kBin = DAF_BIN_DIR;
const std::string kNodeTests = std::string(DAF_SOURCE_DIR) + "/tests/node";

int stop(int pid) { return daf::test::signal_and_wait(pid, SIGINT); }

// `exe args...` with its output in `log`, through the shell.
int spawn_logged(const std::string& command, const fs::path& log) {
  return spawn_process("/bin/sh", {"-c", "exec " + command + " > '" + log.string() + "' 2>&1"});
}

TEST(Foxglove, NodeClientAndChromiumSeeTheRunningStackAndBadClientsAreRefused) {
  const auto options = daf::test::isolated_options();  // exports DAF_DOMAIN_ID and DAF_TOPIC_PREFIX
  const fs::path dir = fs::temp_directory_path() / ("foxglove_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);

  // The bridge first, on a free port.
  const int bridge = spawn_logged("'" + kBin + "/dafctl' foxglove --port 0 --stats '" + (dir / "stats.json").string() + "'", dir / "bridge.log");
  std::smatch port;
  const std::regex serving("serving ws://127\\.0\\.0\\.1:([0-9]+)");
  for (int i = 0; i < 300; ++i) {
    const auto log = read_text(dir / "bridge.log");
    if (std::regex_search(log, port, serving)) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  const auto bridge_log = read_text(dir / "bridge.log");
  ASSERT_TRUE(std::regex_search(bridge_log, port, serving)) << bridge_log;
  const std::string ws = "ws://127.0.0.1:" + port[1].str(), http = "http://127.0.0.1:" + port[1].str() + "/";

  // The probe source's numbered frames, and the whole stack with the belief search and the truth published.
  const int source = spawn_logged("'" + kBin + "/daf_probe_source' --set frames=100000 --set frame_width=64 --set frame_height=48 "
                                  "--set poses=0 --set audio=0 --set rate_hz=20 --set subscribers=0",
                                  dir / "source.log");
  daf::test::StackYaml stack;
  stack.episodes = 40;  // more than the test sees: the stack must outlive both clients (the test stops it)
  stack.max_steps = 120;
  stack.records = (dir / "episodes.jsonl").string();
  stack.sim_params = ", publish_truth: true";
  stack.agent_params = ", belief_search: true";
  std::ofstream(dir / "stack.yaml") << stack_yaml(stack);
  const int launch = spawn_logged("'" + kBin + "/dafctl' launch '" + (dir / "stack.yaml").string() + "'", dir / "launch.log");

  const auto client = run_process({"/usr/bin/node", kNodeTests + "/check_foxglove.mjs", ws, "--seconds", "120"}, 180);
  std::ofstream(dir / "client.log") << client.output;  // kept with the rest when the test fails
  EXPECT_EQ(client.exit_code, 0) << client.output;
  EXPECT_NE(client.output.find("foxglove ok"), std::string::npos) << client.output;
  const auto shot = (dir / "web_view.png").string();
  const auto browser = run_process({"/usr/bin/node", kNodeTests + "/check_web_view.mjs", http, shot, "--seconds", "120"}, 180);
  std::ofstream(dir / "browser.log") << browser.output << "\nexit code " << browser.exit_code << "\n";
  std::cout << browser.output;  // the panels' figures, to see how near their floors a passing run came
  EXPECT_EQ(browser.exit_code, 0) << browser.output;
  EXPECT_NE(browser.output.find("web view ok"), std::string::npos) << browser.output;
  // A screenshot to look at: kept beside the build when asked (DAF_KEEP_SCREENSHOT=path).
  if (const char* keep = std::getenv("DAF_KEEP_SCREENSHOT")) fs::copy_file(shot, keep, fs::copy_options::overwrite_existing);

  stop(launch);
  stop(source);
  EXPECT_EQ(stop(bridge), 0) << read_text(dir / "bridge.log");
  const auto stats = nlohmann::json::parse(read_text(dir / "stats.json"));
  EXPECT_GE(stats.at("protocol_errors").get<int>(), 6) << stats.dump();
  EXPECT_GT(stats.at("dropped").get<int>(), 0) << "the client that stopped reading lost nothing: " << stats.dump();
  EXPECT_EQ(stats.at("bad_messages").get<int>(), 0) << stats.dump();
  EXPECT_GE(stats.at("connections").get<int>(), 5) << stats.dump();
  EXPECT_GE(stats.at("http_requests").get<int>(), 2) << stats.dump();  // the page and its script
  if (!HasFailure()) fs::remove_all(dir);
}

}  // namespace
