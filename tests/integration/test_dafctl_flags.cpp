// dafctl's DDS flags reach what dafctl runs, before or after the subcommand:
// `sim serve` (the simulator in dafctl's own process) and `topic list` are
// seen on the flag's domain and prefix, by this test's own participant; a
// `--transport udp` simulator makes no shared-memory file. The environment
// is cleared first, so only the flags can carry the values. Bad values are
// named errors (exit 2) before anything starts, and a DDS flag on a command
// without DDS is refused.
#include <dirent.h>
#include <gtest/gtest.h>
#include <stdlib.h>

#include <atomic>
#include <future>
#include <string>
#include <thread>

#include "daf/runtime/node.hpp"
#include "support/process.hpp"
#include "support/test_domain.hpp"

namespace {

using namespace std::chrono_literals;
const std::string kDafctl = DAF_BIN_DIR "/dafctl";

struct Flags {
  int domain = daf::test::test_domain();
  std::string prefix = daf::test::test_prefix();
  Flags() {
    for (const char* v : {"DAF_DOMAIN_ID", "DAF_TOPIC_PREFIX", "DAF_TRANSPORT", "DAF_SECURITY_DIR"}) unsetenv(v);
  }
  // The flags, then the command, or the command, then the flags.
  std::vector<std::string> argv(const std::vector<std::string>& command, bool flags_first,
                                const std::vector<std::string>& extra = {}) const {
    std::vector<std::string> flags{"--domain", std::to_string(domain), "--prefix", prefix};
    flags.insert(flags.end(), extra.begin(), extra.end());
    std::vector<std::string> out{kDafctl};
    const auto& first = flags_first ? flags : command;
    const auto& second = flags_first ? command : flags;
    out.insert(out.end(), first.begin(), first.end());
    out.insert(out.end(), second.begin(), second.end());
    return out;
  }
  daf::runtime::NodeOptions node(const std::string& transport = "loopback") const {
    daf::runtime::NodeOptions o;
    o.name = "witness";
    o.domain_id = domain;
    o.topic_prefix = prefix;
    o.transport = transport;
    return o;
  }
};

int fastdds_shm_files() {
  int n = 0;
  DIR* d = opendir("/dev/shm");
  while (dirent* e = readdir(d)) n += std::string(e->d_name).find("fastrtps_") != std::string::npos;
  closedir(d);
  return n;
}

class DafctlFlags : public ::testing::TestWithParam<bool> {};  // true: flags before the subcommand

TEST_P(DafctlFlags, SimServeRunsOnTheFlagsDomainPrefixAndTransport) {
  ASSERT_TRUE(daf::test::shm_is_private()) << "needs a /dev/shm of its own (root) to tell whose files are whose";
  const Flags f;
  daf::runtime::Node witness(f.node("udp"));  // no shared memory of its own
  auto start = witness.make_subscriber<daf_msgs::EpisodeStart>("episode_start", "latched");
  std::atomic<int> shm_seen{0};
  auto serve = std::async(std::launch::async, [&] {
    return daf::test::run_process(f.argv({"sim", "serve", "--config", DAF_SOURCE_DIR "/config/sim/serve.yaml", "--episodes", "1",
                                          "--set", "wait_for_agent=0.5", "--set", "start_timeout=1"},
                                         GetParam(), {"--transport", "udp"}),
                                  120);
  });
  while (serve.wait_for(50ms) != std::future_status::ready) shm_seen = std::max(shm_seen.load(), fastdds_shm_files());
  const auto r = serve.get();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("sim_bridge started on domain " + std::to_string(f.domain)), std::string::npos) << r.output;
  const auto got = start->take(5s);
  ASSERT_TRUE(got.has_value()) << "no EpisodeStart on domain " << f.domain << " topic " << f.prefix << "episode_start\n" << r.output;
  EXPECT_EQ(got->seed(), 1u);
  EXPECT_EQ(shm_seen.load(), 0) << "--transport udp, yet the simulator made shared-memory files";
}

TEST_P(DafctlFlags, TopicListLooksAtTheFlagsDomainAndPrefix) {
  const Flags f;
  daf::runtime::Node witness(f.node());
  auto pub = witness.make_publisher<daf_msgs::Pose2D>("flag_witness", "latched");
  const auto r = daf::test::run_process(f.argv({"topic", "list", "--wait", "2"}, GetParam()), 30);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find(f.prefix + "flag_witness  daf_msgs::Pose2D  (1 writer"), std::string::npos) << r.output;
}

INSTANTIATE_TEST_SUITE_P(BothPositions, DafctlFlags, ::testing::Bool(),
                         [](const ::testing::TestParamInfo<bool>& p) { return p.param ? "before" : "after"; });

TEST(DafctlFlagErrors, BadValuesAreNamedBeforeAnythingStarts) {
  const Flags f;
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases{
      {{"--domain", "300"}, "--domain '300' is neither an integer in 0..232 nor 'free'"},
      {{"--domain", "7x"}, "--domain '7x' is neither an integer"},
      {{"--prefix", "run 7/"}, "--prefix 'run 7/' holds ' '"},
      {{"--transport", "carrier_pigeon"}, "--transport 'carrier_pigeon' is not one of"},
      {{"--security", "/nonexistent/pki"}, "--security '/nonexistent/pki' is not a directory"}};
  for (const bool first : {true, false})
    for (const auto& [flag, message] : cases) {
      std::vector<std::string> argv{kDafctl};
      const std::vector<std::string> command{"topic", "list", "--wait", "30"};
      argv.insert(argv.end(), (first ? flag : command).begin(), (first ? flag : command).end());
      argv.insert(argv.end(), (first ? command : flag).begin(), (first ? command : flag).end());
      const auto t0 = std::chrono::steady_clock::now();
      const auto r = daf::test::run_process(argv, 20);
      EXPECT_EQ(r.exit_code, 2) << flag[0] << " " << flag[1] << ": " << r.output;
      EXPECT_NE(r.output.find(message), std::string::npos) << r.output;
      EXPECT_LT(std::chrono::steady_clock::now() - t0, 10s) << "the 30 s discovery wait ran: the error came late";
    }
  // The environment is checked as early.
  const auto r = daf::test::run_process({kDafctl, "topic", "list", "--wait", "30"}, 20, {"DAF_DOMAIN_ID=999"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("DAF_DOMAIN_ID"), std::string::npos) << r.output;
}

// --domain free: a domain no other process on this host holds (the test's
// own is held), said on stderr, and the command runs in it.
TEST(DafctlDomainFree, LeasesADomainNoOneHereHolds) {
  const Flags f;
  const auto r = daf::test::run_process({kDafctl, "--domain", "free", "topic", "list", "--wait", "1"}, 30);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string said = "dafctl: --domain free: DDS domain ";
  const auto at = r.output.find(said);
  ASSERT_NE(at, std::string::npos) << r.output;
  const int domain = std::stoi(r.output.substr(at + said.size()));
  EXPECT_GE(domain, 1);
  EXPECT_LE(domain, 232);
  EXPECT_NE(domain, daf::test::test_domain());
}

TEST(DafctlFlagErrors, ADdsFlagOnACommandWithoutDdsIsRefused) {
  const Flags f;
  for (const bool first : {true, false}) {
    const auto r = daf::test::run_process(
        f.argv({"sim", "rir", "--room", "6,5,3", "--materials", "ParquetOnConcrete,PlasterSmooth,AcousticCeilingTiles", "--source",
                "1,1,1.2", "--listener", "4,3,1.6,90", "--out", "/tmp/never_written.wav"},
               first),
        30);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("'dafctl sim rir' does not use DDS"), std::string::npos) << r.output;
  }
}

}  // namespace
