// Interoperability with Eclipse Cyclone DDS 0.10: our Fast DDS processes and a
// Cyclone C program (cyclone_peer, types from the same IDL) exchange
// daf_msgs::BinauralAudio over UDP on loopback, and every byte must arrive.
//
//   FastDdsToCyclone: daf_probe_source publishes; cyclone_peer receive-audio
//     writes what it took to a file; each record must equal, byte for byte,
//     the record of daf::probe::make_audio(n, 4410).
//   CycloneToFastDds: cyclone_peer publish-audio publishes; our
//     Subscriber<BinauralAudio> (profile "stream") takes; each message must
//     equal the same pattern with frame_id "cyclone_head".
//
// Each test runs on a domain no other test holds (support/test_domain.hpp)
// with its own topic prefix, so it can run in parallel with any other test. Child output goes to files
// that are printed when a test fails.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "daf/runtime/node.hpp"
#include "probe_pattern.hpp"
#include "support/test_domain.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

constexpr std::uint32_t kMessages = 50;
constexpr std::uint32_t kFrames = 4410;  // 0.1 s of 44.1 kHz stereo: 35 KB a message
constexpr int kPeerTimeoutS = 30;        // the peer's own bound on its run
constexpr auto kWaitTimeout = 40s;       // ours on a child: the peer's plus slack

// ---------------------------------------------------------------- records

// The record cyclone_peer writes for a sample (see cyclone_peer.c), host byte order:
// u32 seq, u32 sample_rate, u16 channels, u32 n, n x f32, u32 frame_id length, frame_id bytes,
// u8 listener_valid, f64 listener_x, listener_y, listener_yaw.
template <class T>
void append(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}

std::string record_of(const daf_msgs::BinauralAudio& m) {
  std::string r;
  append(r, m.header().seq());
  append(r, m.sample_rate());
  append(r, m.channels());
  append(r, static_cast<std::uint32_t>(m.samples().size()));
  r.append(reinterpret_cast<const char*>(m.samples().data()), m.samples().size() * sizeof(float));
  append(r, static_cast<std::uint32_t>(m.header().frame_id().size()));
  r.append(m.header().frame_id());
  append(r, static_cast<std::uint8_t>(m.listener_valid()));
  append(r, m.listener_x());
  append(r, m.listener_y());
  append(r, m.listener_yaw());
  return r;
}

// The n-th message the pattern defines, as sent by `frame_id`'s sender. The
// probe sends no listener pose; cyclone_peer sends the pose of its pattern
// (listener_valid, x = n / 2, y = -n / 4, yaw = n / 1000).
daf_msgs::BinauralAudio expected_audio(std::uint32_t n, const std::string& frame_id) {
  auto m = daf::probe::make_audio(n, kFrames);
  m.header().frame_id(frame_id);
  if (frame_id == "cyclone_head") {
    m.listener_valid(true);
    m.listener_x(n / 2.0);
    m.listener_y(-(n / 4.0));
    m.listener_yaw(n / 1000.0);
  }
  return m;
}

// "" when `got` equals `want` byte for byte, else where the first difference is.
std::string compare_record(const std::string& got, const std::string& want, std::uint32_t index) {
  if (got == want) return {};
  std::size_t at = 0;
  while (at < got.size() && at < want.size() && got[at] == want[at]) ++at;
  // Name the field of the first differing byte.
  const std::size_t head = 4 + 4 + 2 + 4;
  const std::size_t samples_end = head + kFrames * 2 * sizeof(float);
  const std::size_t frame_id_end = samples_end + 4 + (want.size() - samples_end - 4 - 1 - 3 * sizeof(double));
  std::string field = at < 4    ? "seq"
                      : at < 8  ? "sample_rate"
                      : at < 10 ? "channels"
                      : at < 14 ? "sample count"
                      : at < samples_end ? "samples[" + std::to_string((at - head) / 4) + "]"
                      : at < frame_id_end ? "frame_id"
                                          : "listener pose";
  std::ostringstream s;
  s << "record " << index << ": " << got.size() << " bytes, expected " << want.size()
    << "; first difference at byte " << at << " (" << field << ")";
  return s.str();
}

// ---------------------------------------------------------------- children

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// A child process whose stdout and stderr go to a log file. Killed and reaped
// at the latest when the object goes.
class Child {
 public:
  Child(std::string name, std::vector<std::string> argv, const std::vector<std::string>& env_overrides,
        fs::path log)
      : name_(std::move(name)), log_(std::move(log)) {
    // Everything the child needs is prepared before fork(): the parent has
    // threads, so the child may only make async-signal-safe calls.
    std::vector<std::string> env;
    for (char** e = environ; *e; ++e) {
      const std::string entry(*e);
      const auto key = entry.substr(0, entry.find('=') + 1);
      bool overridden = false;
      for (const auto& o : env_overrides) overridden |= o.compare(0, key.size(), key) == 0;
      if (!overridden) env.push_back(entry);
    }
    env.insert(env.end(), env_overrides.begin(), env_overrides.end());
    std::vector<char*> cargv, cenv;
    for (auto& a : argv) cargv.push_back(a.data());
    cargv.push_back(nullptr);
    for (auto& e : env) cenv.push_back(e.data());
    cenv.push_back(nullptr);
    const std::string log_path = log_.string();

    pid_ = fork();
    if (pid_ == 0) {
      prctl(PR_SET_PDEATHSIG, SIGKILL);  // never outlive a crashed test
      const int fd = open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
      if (fd >= 0) {
        dup2(fd, STDOUT_FILENO);
        dup2(fd, STDERR_FILENO);
      }
      const int null = open("/dev/null", O_RDONLY);
      if (null >= 0) dup2(null, STDIN_FILENO);
      // No inherited sockets, shared-memory segments or locks of our participant.
      close_range(3, ~0u, 0);
      execve(cargv[0], cargv.data(), cenv.data());
      static const char msg[] = "execve failed\n";
      [[maybe_unused]] auto ignored = write(STDERR_FILENO, msg, sizeof msg - 1);
      _exit(127);
    }
  }
  ~Child() { stop(); }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  bool started() const { return pid_ > 0; }
  const std::string& name() const { return name_; }
  const fs::path& log() const { return log_; }

  // Exit code after waiting up to `timeout`; nothing if still running.
  // 128 + signal for a child killed by a signal.
  std::optional<int> wait(std::chrono::milliseconds timeout) {
    if (status_) return status_;
    if (pid_ <= 0) return std::nullopt;
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      int status = 0;
      const pid_t r = waitpid(pid_, &status, WNOHANG);
      if (r == pid_) {
        status_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        return status_;
      }
      if (r < 0) {
        status_ = -1;
        return status_;
      }
      if (std::chrono::steady_clock::now() >= deadline) return std::nullopt;
      std::this_thread::sleep_for(5ms);
    }
  }

  // SIGTERM, then SIGKILL if it does not exit within `grace`; its exit code.
  int stop(std::chrono::milliseconds grace = 10s) {
    if (pid_ <= 0) return -1;
    if (auto s = wait(0ms)) return *s;
    kill(pid_, SIGTERM);
    if (auto s = wait(grace)) return *s;
    kill(pid_, SIGKILL);
    return wait(std::chrono::hours(1)).value_or(-1);
  }

 private:
  std::string name_;
  fs::path log_;
  pid_t pid_ = -1;
  std::optional<int> status_;
};

// ---------------------------------------------------------------- fixture

class CycloneInterop : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    const std::string test = std::string(info->test_suite_name()) + "." + info->name();
    const int pid = static_cast<int>(getpid());
    const std::size_t seed = std::hash<std::string>{}(test) ^ (static_cast<std::size_t>(pid) * 2654435761u) ^
                             static_cast<std::size_t>(::testing::UnitTest::GetInstance()->random_seed());
    domain_ = daf::test::test_domain();  // held by no other test on this machine
    // Topic names of both vendors allow letters, digits, '_' and '/'.
    prefix_ = "cyclone_interop_" + std::to_string(pid) + "_" + std::to_string(seed % 1000000) + "/";
    topic_ = prefix_ + "interop/audio";
    dir_ = fs::temp_directory_path() / ("daf_" + std::string(info->name()) + "_" + std::to_string(pid));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::string uri = "file://" + std::string(INTEROP_XML);
    // DAF_INTEROP_TRACE=1: Cyclone discovery traces next to the logs.
    if (const char* t = std::getenv("DAF_INTEROP_TRACE"); t && std::string(t) == "1")
      uri += ",<Tracing><Category>discovery,data</Category><OutputFile>" + (dir_ / "cyclone_trace.log").string() +
             "</OutputFile></Tracing>";
    cyclone_env_ = {"CYCLONEDDS_URI=" + uri};
    daf_env_ = {"DAF_DOMAIN_ID=" + std::to_string(domain_), "DAF_TOPIC_PREFIX=" + prefix_, "DAF_TRANSPORT=loopback"};
    std::cout << "domain " << domain_ << ", topic '" << topic_ << "', logs in " << dir_.string() << std::endl;
  }

  void TearDown() override {
    for (auto& c : children_) c->stop();
    if (HasFailure()) {
      for (auto& c : children_) {
        std::cout << "----- " << c->name() << " (" << c->log().string() << ") -----\n"
                  << read_file(c->log()) << "----- end of " << c->name() << " -----" << std::endl;
      }
      std::cout << "files kept in " << dir_.string() << std::endl;
    } else {
      std::error_code ignored;
      fs::remove_all(dir_, ignored);
    }
  }

  Child& spawn(const std::string& name, std::vector<std::string> argv, const std::vector<std::string>& env) {
    children_.push_back(std::make_unique<Child>(name, std::move(argv), env, dir_ / (name + ".log")));
    EXPECT_TRUE(children_.back()->started()) << "cannot start " << name;
    return *children_.back();
  }

  int domain_ = 0;
  std::string prefix_, topic_;
  fs::path dir_;
  std::vector<std::string> cyclone_env_, daf_env_;
  std::vector<std::unique_ptr<Child>> children_;
};

// ---------------------------------------------------------------- tests

TEST_F(CycloneInterop, FastDdsToCyclone) {
  const fs::path out = dir_ / "received.bin";
  Child& peer = spawn("cyclone_peer",
                      {CYCLONE_PEER_PATH, "receive-audio", std::to_string(domain_), topic_,
                       std::to_string(kMessages), out.string(), std::to_string(kPeerTimeoutS)},
                      cyclone_env_);
  Child& source = spawn("daf_probe_source",
                        {std::string(DAF_BIN_DIR) + "/daf_probe_source", "--name", "interop_source",
                         "--set", "frames=0", "--set", "poses=0", "--set", "audio=" + std::to_string(kMessages),
                         "--set", "audio_frames=" + std::to_string(kFrames), "--set", "rate_hz=0",
                         "--set", "wait_timeout=" + std::to_string(kPeerTimeoutS), "--set", "start_delay=1.0", "--remap", "audio=interop/audio"},
                        daf_env_);

  const auto peer_exit = peer.wait(kWaitTimeout);
  ASSERT_TRUE(peer_exit.has_value()) << "cyclone_peer still running after the timeout";
  EXPECT_EQ(*peer_exit, 0) << "cyclone_peer receive-audio failed (1: timeout before all messages arrived)";
  EXPECT_EQ(source.stop(), 0) << "daf_probe_source did not shut down cleanly";

  const std::string data = read_file(out);
  std::size_t at = 0;
  std::uint32_t records = 0;
  for (std::uint32_t n = 0; n < kMessages && at < data.size(); ++n, ++records) {
    const std::string want = record_of(expected_audio(n, "probe_head"));
    const std::string got = data.substr(at, want.size());
    const std::string diff = compare_record(got, want, n);
    ASSERT_TRUE(diff.empty()) << diff;
    at += want.size();
  }
  EXPECT_EQ(records, kMessages) << "cyclone_peer wrote " << records << " complete records";
  EXPECT_EQ(at, data.size()) << "bytes after the last expected record";
}

TEST_F(CycloneInterop, CycloneToFastDds) {
  daf::runtime::NodeOptions options;
  options.name = "interop_test";
  options.domain_id = domain_;
  options.topic_prefix = prefix_;
  options.transport = "loopback";
  daf::runtime::Node node(options);
  auto sub = node.make_subscriber<daf_msgs::BinauralAudio>("interop/audio", "stream");
  ASSERT_EQ(sub->topic_name(), topic_);
  std::vector<std::string> invalid;
  sub->on_invalid([&](const std::string& why) { invalid.push_back(why); });

  Child& peer = spawn("cyclone_peer",
                      {CYCLONE_PEER_PATH, "publish-audio", std::to_string(domain_), topic_,
                       std::to_string(kMessages), std::to_string(kFrames), std::to_string(kPeerTimeoutS)},
                      cyclone_env_);

  const auto deadline = std::chrono::steady_clock::now() + kWaitTimeout;
  std::uint32_t received = 0;
  while (received < kMessages) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left <= 0ms) break;
    auto m = sub->take(left);
    if (!m) break;
    const std::string diff = compare_record(record_of(*m), record_of(expected_audio(received, "cyclone_head")), received);
    ASSERT_TRUE(diff.empty()) << diff;
    ++received;
  }
  EXPECT_EQ(received, kMessages) << "messages received from cyclone_peer before the timeout";
  EXPECT_TRUE(invalid.empty()) << invalid.size() << " messages rejected, first: " << invalid.front();

  const auto peer_exit = peer.wait(kWaitTimeout);
  ASSERT_TRUE(peer_exit.has_value()) << "cyclone_peer still running after the timeout";
  EXPECT_EQ(*peer_exit, 0) << "cyclone_peer publish-audio failed (1: no reader, or no acknowledgments in time)";
}

// A whole episode: sim_bridge (Fast DDS) against an agent on Cyclone DDS,
// frames of 650 kB over UDP (shared memory does not cross vendors).
TEST_F(CycloneInterop, CycloneAgentPlaysAnEpisodeAgainstSimBridge) {
  const fs::path records = dir_ / "episodes.jsonl";
  Child& sim = spawn("daf_sim_bridge",
                     {SIM_BRIDGE_PATH, "--config", std::string(DAF_SOURCE_DIR) + "/config/sim/serve.yaml", "--set", "episodes=1",
                      "--set", "seed=9", "--set", "records=" + records.string()},
                     daf_env_);
  Child& agent = spawn("cyclone_agent", {CYCLONE_AGENT_PATH, std::to_string(domain_), prefix_, "1", "90"}, cyclone_env_);
  const auto agent_exit = agent.wait(120s);
  ASSERT_TRUE(agent_exit.has_value()) << "cyclone_agent still running";
  EXPECT_EQ(*agent_exit, 0) << "cyclone_agent did not finish its episode";
  const auto sim_exit = sim.wait(30s);
  ASSERT_TRUE(sim_exit.has_value()) << "sim_bridge still running after its one episode";
  EXPECT_EQ(*sim_exit, 0);
  // The agent saw the episode end, and the simulator recorded its actions.
  const std::string log = read_file(agent.log());
  EXPECT_NE(log.find("status "), std::string::npos) << log;
  std::ifstream in(records);
  std::string line;
  ASSERT_TRUE(std::getline(in, line)) << "no episode record";
  const auto r = nlohmann::json::parse(line);
  const auto& acts = r["actions"];
  // cyclone_agent.c's script: three turns, the torso down, up, and up past
  // the top (1.2 - 0.3 + 0.5 = 1.4 m, then 1.9 > 1.7: ignored), a move, claims.
  ASSERT_GE(acts.size(), 8u);
  EXPECT_EQ(acts[0], "turn_left");
  EXPECT_EQ(acts[2], "turn_left");
  EXPECT_EQ(acts[3], "torso_down");
  EXPECT_EQ(acts[4], "torso_up");
  EXPECT_EQ(acts[5], "torso_up");
  EXPECT_EQ(acts[6], "move_forward");
  EXPECT_EQ(acts[7], "found");
  EXPECT_EQ(r["outcome"]["height_adjustments"], 2);
  EXPECT_EQ(r["outcome"]["torso_limits"], 1);
  EXPECT_NEAR(r["camera_heights"][6].get<double>(), 1.4, 1e-9);
  EXPECT_TRUE(r["outcome"]["done"].get<bool>());
  const std::string reason = r["outcome"]["reason"];
  EXPECT_TRUE(reason == "claims_exhausted" || reason == "found") << reason;
  EXPECT_NE(log.find("reason=" + reason), std::string::npos) << log;
}

}  // namespace
