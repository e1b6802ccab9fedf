// Distributed launch: one launch file, two hosts. Each host is a network
// namespace of its own, joined to the other by a veth pair; `dafctl launch
// FILE --host NAME` starts that host's share with UDP only (transport
// lan_udp: no shared memory, though the namespaces share /dev/shm), the
// parts find each other by multicast discovery over the veth link, and the
// stack completes its episodes. The perception processes run on "base",
// the simulator, the mapper and the agent on "robot", so every sound,
// inference and loss map crosses the link.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <future>
#include <nlohmann/json.hpp>
#include <regex>
#include <thread>

#include "support/process.hpp"
#include "support/stack_yaml.hpp"
#include "support/test_domain.hpp"

namespace {

namespace fs = std::filesystem;
using daf::test::run_process;

const std::string kBin = DAF_BIN_DIR;
const std::string kIp = "/usr/sbin/ip";

std::string stack(const fs::path& records, const std::string& discovery_server = "") {
  daf::test::StackYaml s;
  s.episodes = 2;
  s.seed = 4;
  s.max_steps = 60;
  s.records = records.string();
  s.header = "transport: lan_udp\n";
  if (!discovery_server.empty()) s.header += "discovery_server: " + discovery_server + "\n";
  s.hosts = {{"sim_bridge", "robot"}, {"vision_mapper", "robot"}, {"agent", "robot"}, {"sound_perception", "base"}, {"modular_predictor", "base"}};
  return stack_yaml(s);
}

// Two namespaces joined by a veth pair, removed when it goes.
class TwoHosts {
 public:
  // Named after the test's domain, which no other running test holds.
  TwoHosts(bool multicast, int domain) {
    const auto id = std::to_string(domain);
    ns_ = {"daf_robot_" + id, "daf_base_" + id};
    veth_ = {"dvr" + id, "dvb" + id};
    const std::string net = "10.201." + id + ".";
    address_ = {net + "1", net + "2"};
    for (const auto& ns : ns_) ok_ &= ip({"netns", "add", ns});
    ok_ &= ip({"link", "add", veth_[0], "type", "veth", "peer", "name", veth_[1]});
    for (int i = 0; i < 2 && ok_; ++i) {
      ok_ &= ip({"link", "set", veth_[i], "netns", ns_[i]});
      ok_ &= ip({"-n", ns_[i], "addr", "add", address_[i] + "/24", "dev", veth_[i]});
      ok_ &= ip({"-n", ns_[i], "link", "set", veth_[i], "up"});
      ok_ &= ip({"-n", ns_[i], "link", "set", "lo", "up"});
      // Multicast discovery leaves by the veth link; without the route there is no multicast.
      if (multicast) ok_ &= ip({"-n", ns_[i], "route", "add", "224.0.0.0/4", "dev", veth_[i]});
    }
  }
  ~TwoHosts() {
    for (const auto& ns : ns_) ip({"netns", "del", ns});
  }
  bool ok() const { return ok_; }
  const std::string& error() const { return error_; }
  const std::string& ns(int i) const { return ns_[i]; }
  const std::string& address(int i) const { return address_[i]; }
  // Bytes the host's veth end has sent.
  long long tx_bytes(int i) const {
    const auto r = run_process({kIp, "-n", ns_[i], "-s", "link", "show", veth_[i]}, 10);
    std::smatch m;
    const std::regex tx(R"(TX:[^\n]*\n\s*(\d+))");
    return std::regex_search(r.output, m, tx) ? std::stoll(m[1]) : -1;
  }

 private:
  bool ip(const std::vector<std::string>& args) {
    std::vector<std::string> argv{kIp};
    argv.insert(argv.end(), args.begin(), args.end());
    const auto r = run_process(argv, 10);
    if (r.exit_code != 0) {
      std::string cmd;
      for (const auto& a : argv) cmd += a + " ";
      error_ += cmd + ": " + r.output;
    }
    return r.exit_code == 0;
  }
  std::vector<std::string> ns_, veth_, address_;
  bool ok_ = true;
  std::string error_;
};

// Discovery by multicast, or (no multicast route at all) through a Fast DDS
// discovery server on the robot host.
class Distributed : public ::testing::TestWithParam<std::string> {};

TEST_P(Distributed, AStackSplitOverTwoHostsPlaysItsEpisodesOverUdp) {
  const bool multicast = GetParam() == "multicast";
  const auto options = daf::test::isolated_options();
  TwoHosts hosts(multicast, options.domain_id);
  ASSERT_TRUE(hosts.ok()) << "could not make the two network namespaces (root and iproute2 needed): " << hosts.error();
  const fs::path dir = fs::temp_directory_path() / ("distributed_" + GetParam() + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string server_address;
  int server = -1;
  if (!multicast) {
    const std::string port = std::to_string(20000 + getpid() % 20000);
    server_address = hosts.address(0) + ":" + port;
    server = daf::test::spawn_process(kIp, {"netns", "exec", hosts.ns(0), "/usr/bin/fast-discovery-server", "-i", "0", "-l",
                                            hosts.address(0), "-p", port});
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
  std::ofstream(dir / "stack.yaml") << stack(dir / "episodes.jsonl", server_address);
  const auto launch = [&](int host, const std::string& name) {
    return run_process({kIp, "netns", "exec", hosts.ns(host), kBin + "/dafctl", "--domain", std::to_string(options.domain_id),
                        "--prefix", options.topic_prefix, "launch", (dir / "stack.yaml").string(), "--host", name},
                       240, {"DAF_TEST_HOST=" + name + std::to_string(getpid())});
  };
  auto base = std::async(std::launch::async, launch, 1, "base");
  auto robot = std::async(std::launch::async, launch, 0, "robot");
  const auto r = robot.get();
  // The base host serves until stopped.
  for (const int pid : daf::test::processes_with_env("DAF_TEST_HOST=base" + std::to_string(getpid()))) kill(pid, SIGINT);
  const auto b = base.get();
  if (server > 0) {
    kill(server, SIGINT);
    waitpid(server, nullptr, 0);
  }

  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(b.exit_code, 0) << b.output;
  EXPECT_NE(r.output.find("started sim_bridge"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("started sound_perception"), std::string::npos) << "the robot host ran the base's share";
  EXPECT_NE(b.output.find("started sound_perception"), std::string::npos) << b.output;
  EXPECT_EQ(b.output.find("started agent"), std::string::npos) << "the base host ran the robot's share";
  std::ifstream in(dir / "episodes.jsonl");
  int episodes = 0;
  for (std::string line; std::getline(in, line); ++episodes) {
    const auto e = nlohmann::json::parse(line);
    EXPECT_EQ(e["outcome"]["reason"].get<std::string>().find("timeout"), std::string::npos) << line;
    EXPECT_GT(e["outcome"]["actions"].get<int>(), 0) << line;
  }
  EXPECT_EQ(episodes, 2) << r.output;
  std::cout << GetParam() << ": " << episodes << " episodes; over the link the robot sent " << hosts.tx_bytes(0)
            << " bytes, the base " << hosts.tx_bytes(1) << "\n";
  // Every sound crossed the link to the base, every inference and loss map back.
  EXPECT_GT(hosts.tx_bytes(0), 200000) << "the robot sent little over the link";
  EXPECT_GT(hosts.tx_bytes(1), 20000) << "the base sent little over the link";
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Discovery, Distributed, ::testing::Values("multicast", "discovery_server"),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

TEST(DistributedLaunch, HostSelectionNamesTheHostsThereAre) {
  const fs::path dir = fs::temp_directory_path() / ("distributed_hosts_" + std::to_string(getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "stack.yaml") << stack(dir / "episodes.jsonl");
  const auto r = run_process({kBin + "/dafctl", "launch", (dir / "stack.yaml").string(), "--host", "moon"}, 30);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("no component names host 'moon' (hosts: base, robot)"), std::string::npos) << r.output;
  fs::remove_all(dir);
}

}  // namespace
