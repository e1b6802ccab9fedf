// DDS-Security: `dafctl security init` makes a CA, identities and signed
// policies that openssl itself verifies; the whole stack, launched with
// them, plays an episode over loopback UDP while two intruders (a
// participant with no certificate, and one whose certificate comes from
// another CA) can neither read any topic nor inject into one; and a packet
// capture of the test's domain on the loopback interface (tshark) holds none
// of the stack's plaintext, where the same capture does hold a control
// message sent without security.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <future>
#include <sstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "daf/runtime/node.hpp"
#include "support/process.hpp"
#include "support/stack_yaml.hpp"
#include "support/test_domain.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

const std::string kBin = DAF_BIN_DIR;
const std::vector<std::string> kComponents{"sim_bridge", "sound_perception", "modular_predictor", "vision_mapper", "agent"};

std::string read_all(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string stack(const fs::path& records) {
  daf::test::StackYaml s;
  s.seed = 5;
  s.max_steps = 40;
  // The observer is passive: nothing in the stack waits for it, and under
  // load its handshakes with the simulator once ended after the episode
  // (the observer saw no pose). Like the recorder's (test_record_replay),
  // it gets time to authenticate before the first episode.
  s.sim_params = ", start_delay: 3";
  s.records = records.string();
  return stack_yaml(s);
}

daf::runtime::NodeOptions options_as(daf::runtime::NodeOptions o, const std::string& name, const std::string& security_dir) {
  o.name = name;
  o.transport = "udp";  // every byte on lo, where the capture sees it
  o.security_dir = security_dir;
  o.security_identity = security_dir.empty() ? "" : name;
  return o;
}

// Counts what a participant receives on the stack's topics, and tries to inject actions.
struct Intruder {
  Intruder(const daf::runtime::NodeOptions& o)
      : node(o),
        pose(node.make_subscriber<daf_msgs::Pose2D>("pose", "latched")),
        start(node.make_subscriber<daf_msgs::EpisodeStart>("episode_start", "latched")),
        health(node.make_subscriber<daf_msgs::ComponentHealth>("health", "latched")),
        action(node.make_publisher<daf_msgs::AgentAction>("action", "command")) {
    pose->on_message([this](const daf_msgs::Pose2D&) { ++received; });
    start->on_message([this](const daf_msgs::EpisodeStart&) { ++received; });
    health->on_message([this](const daf_msgs::ComponentHealth&) { ++received; });
  }
  void inject() {
    daf_msgs::AgentAction a;
    a.header().stamp_ns(1);
    a.action(static_cast<daf_msgs::ActionType>(77));  // the simulator would report it, were it to arrive
    (void)action->publish(a);
  }
  daf::runtime::Node node;
  std::unique_ptr<daf::runtime::Subscriber<daf_msgs::Pose2D>> pose;
  std::unique_ptr<daf::runtime::Subscriber<daf_msgs::EpisodeStart>> start;
  std::unique_ptr<daf::runtime::Subscriber<daf_msgs::ComponentHealth>> health;
  std::unique_ptr<daf::runtime::Publisher<daf_msgs::AgentAction>> action;
  std::atomic<int> received{0};
};

// tshark capturing into `file`, until destroyed, every UDP datagram on lo
// sent to a port of `domain`: RTPS gives domain d the 250 ports from
// 7400 + 250 d (discovery and user data, multicast and unicast), so the
// traffic of tests on other domains beside this one is not in the capture.
// The last domain's range ends past the highest UDP port, 65535 (RTPS's own
// ports there stay below it), and tshark refuses a range that does.
class Capture {
 public:
  Capture(const fs::path& file, int domain) : file_(file) {
    const int first = 7400 + 250 * domain;
    const int last = std::min(first + 249, 65535);
    const std::string filter = "udp dst portrange " + std::to_string(first) + "-" + std::to_string(last);
    pid_ = daf::test::spawn_process("/usr/bin/tshark", {"-i", "lo", "-f", filter, "-w", file.string(), "-q"});
    for (int i = 0; i < 100 && !fs::exists(file); ++i) std::this_thread::sleep_for(100ms);
    EXPECT_TRUE(fs::exists(file)) << "tshark did not start capturing";
    std::this_thread::sleep_for(500ms);
  }
  ~Capture() {
    kill(pid_, SIGINT);
    int status = 0;
    waitpid(pid_, &status, 0);
  }

 private:
  fs::path file_;
  int pid_ = -1;
};

TEST(Security, InitMakesAPkiThatOpensslVerifies) {
  const fs::path dir = fs::temp_directory_path() / ("security_pki_" + std::to_string(getpid()));
  fs::remove_all(dir);
  auto r = daf::test::run_process({kBin + "/dafctl", "security", "init", dir.string(), "--identity", "agent", "--identity", "sim_bridge"}, 60);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const std::string id : {"agent", "sim_bridge"}) {
    const auto d = dir / "identities" / id;
    auto v = daf::test::run_process({"/usr/bin/openssl", "verify", "-CAfile", (dir / "ca/ca.pem").string(), (d / "cert.pem").string()}, 30);
    EXPECT_EQ(v.exit_code, 0) << v.output;
    auto subject = daf::test::run_process({"/usr/bin/openssl", "x509", "-noout", "-subject", "-in", (d / "cert.pem").string()}, 30);
    EXPECT_NE(subject.output.find("CN = " + id), std::string::npos) << subject.output;
    auto p = daf::test::run_process({"/usr/bin/openssl", "smime", "-verify", "-in", (d / "permissions.p7s").string(), "-CAfile",
                                     (dir / "ca/ca.pem").string(), "-out", (d / "verified.xml").string()},
                                    30);
    EXPECT_EQ(p.exit_code, 0) << p.output;
    EXPECT_EQ(read_all(d / "verified.xml").find("<subject_name>CN=" + id + "</subject_name>") != std::string::npos, true);
    EXPECT_EQ(fs::status(d / "key.pem").permissions() & (fs::perms::group_all | fs::perms::others_all), fs::perms::none);
  }
  auto g = daf::test::run_process({"/usr/bin/openssl", "smime", "-verify", "-in", (dir / "governance.p7s").string(), "-CAfile",
                                   (dir / "ca/ca.pem").string(), "-out", "/dev/null"},
                                  30);
  EXPECT_EQ(g.exit_code, 0) << g.output;
  // Again: the CA and the identities are kept, a new one is added.
  const auto ca_before = read_all(dir / "ca/ca.pem");
  r = daf::test::run_process({kBin + "/dafctl", "security", "init", dir.string(), "--identity", "agent", "--identity", "observer"}, 60);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(read_all(dir / "ca/ca.pem"), ca_before);
  EXPECT_NE(r.output.find("agent already has an identity"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(dir / "identities/observer/cert.pem"));
  // A bad name is refused before anything is made.
  r = daf::test::run_process({kBin + "/dafctl", "security", "init", dir.string(), "--identity", "a/b"}, 60);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("identity 'a/b'"), std::string::npos) << r.output;
  fs::remove_all(dir);
}

TEST(Security, IntrudersCanNeitherReadNorInjectAndNothingIsPlaintext) {
  const auto base = daf::test::isolated_options();
  const fs::path dir = fs::temp_directory_path() / ("security_stack_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::vector<std::string> init{kBin + "/dafctl", "security", "init", (dir / "pki").string(), "--identity", "observer"};
  for (const auto& c : kComponents) init.insert(init.end(), {"--identity", c});
  auto r = daf::test::run_process(init, 120);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = daf::test::run_process({kBin + "/dafctl", "security", "init", (dir / "other").string(), "--identity", "observer"}, 60);
  ASSERT_EQ(r.exit_code, 0) << r.output;

  // The control, in a capture of its own: a message sent without security
  // is seen, type names and all.
  const std::string marker = "plaintext-marker-" + std::to_string(getpid());
  {
    Capture control(dir / "control.pcap", base.domain_id);
    daf::runtime::Node plain_a(options_as(base, "plain_a", "")), plain_b(options_as(base, "plain_b", ""));
    auto pub = plain_a.make_publisher<daf_msgs::Pose2D>("control", "latched");
    auto sub = plain_b.make_subscriber<daf_msgs::Pose2D>("control", "latched");
    ASSERT_TRUE(pub->wait_for_subscribers(1, 10s));
    daf_msgs::Pose2D p;
    p.header().frame_id(marker);
    ASSERT_TRUE(pub->publish(p));
    ASSERT_TRUE(sub->take(5s).has_value());
    std::this_thread::sleep_for(300ms);
  }
  const std::string control = read_all(dir / "control.pcap");
  EXPECT_NE(control.find(marker), std::string::npos) << "the control message is not in its capture: the check below proves nothing";
  EXPECT_NE(control.find("daf_msgs::Pose2D"), std::string::npos) << "the control's type name is not in its capture";

  // The capture of the secure run: every UDP datagram of this domain on lo.
  const fs::path pcap = dir / "lo.pcap";
  auto capture = std::make_unique<Capture>(pcap, base.domain_id);
  Intruder no_certificate(options_as(base, "observer", ""));
  Intruder other_ca(options_as(base, "observer", (dir / "other").string()));
  daf::runtime::Node observer(options_as(base, "observer", (dir / "pki").string()));
  auto observed_pose = observer.make_subscriber<daf_msgs::Pose2D>("pose", "latched");
  auto observed_health = observer.make_subscriber<daf_msgs::ComponentHealth>("health", "command");
  std::atomic<int> poses{0};
  std::vector<std::string> injected;
  std::mutex mutex;
  observed_pose->on_message([&](const daf_msgs::Pose2D&) { ++poses; });
  observed_health->on_message([&](const daf_msgs::ComponentHealth& h) {
    std::lock_guard<std::mutex> lock(mutex);
    if (h.last_error().find("invalid action") != std::string::npos) injected.push_back(h.name() + ": " + h.last_error());
  });

  std::ofstream(dir / "stack.yaml") << stack(dir / "episodes.jsonl");
  auto launch = std::async(std::launch::async, [&] {
    return daf::test::run_process({kBin + "/dafctl", "--domain", std::to_string(base.domain_id), "--prefix", base.topic_prefix,
                                   "--transport", "udp", "--security", (dir / "pki").string(), "launch", (dir / "stack.yaml").string()},
                                  240);
  });
  while (launch.wait_for(200ms) != std::future_status::ready) {
    no_certificate.inject();
    other_ca.inject();
  }
  const auto result = launch.get();
  capture.reset();

  ASSERT_EQ(result.exit_code, 0) << result.output;
  std::ifstream in(dir / "episodes.jsonl");
  std::string line;
  ASSERT_TRUE(std::getline(in, line)) << result.output;
  const auto episode = nlohmann::json::parse(line);
  EXPECT_EQ(episode["outcome"]["reason"].get<std::string>().find("timeout"), std::string::npos) << line;
  EXPECT_GT(poses.load(), 0) << "the certified observer saw no pose";
  EXPECT_EQ(no_certificate.received.load(), 0) << "a participant without a certificate read the stack's topics";
  EXPECT_EQ(other_ca.received.load(), 0) << "a participant certified by another CA read the stack's topics";
  EXPECT_EQ(no_certificate.action->matched(), 0);
  EXPECT_EQ(other_ca.action->matched(), 0);
  {
    std::lock_guard<std::mutex> lock(mutex);
    EXPECT_TRUE(injected.empty()) << "an intruder's action reached the simulator: " << injected.front();
  }

  const std::string bytes = read_all(pcap);
  ASSERT_GT(bytes.size(), 100000u) << "the capture is nearly empty";
  const std::string scene = episode["scene"].get<std::string>();  // the EpisodeStart's scene_id
  // The intruder without a certificate announces its own endpoints (pose,
  // episode_start, health, action) in plaintext, as any unsecured
  // participant does; what must not be seen is the stack's: topics and
  // types no intruder uses, and the contents of its messages.
  const std::vector<std::string> plaintext{base.topic_prefix + "rgbd", base.topic_prefix + "occupancy", base.topic_prefix + "inference",
                                           "daf_msgs::RgbdFrame", "daf_msgs::OccupancyGrid", "daf_msgs::SoundInference",
                                           "daf_msgs::LossMap", "head_camera", scene};
  for (const auto& plain : plaintext) EXPECT_EQ(bytes.find(plain), std::string::npos) << "'" << plain << "' is in plaintext on lo";
  fs::remove_all(dir);
}

}  // namespace
