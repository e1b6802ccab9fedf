// dafctl topic list / echo / hz against a live component process.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <sstream>

#include "support/process.hpp"
#include "support/test_domain.hpp"

namespace {

const std::string kBin = DAF_BIN_DIR;

// A probe source publishing poses at 50 Hz for a minute, killed at the end.
class LiveSource {
 public:
  LiveSource() {
    pid_ = fork();
    if (pid_ == 0) {
      const std::string exe = kBin + "/daf_probe_source";
      execl(exe.c_str(), exe.c_str(), "--set", "frames=0", "--set", "audio=0", "--set", "poses=3000", "--set",
            "rate_hz=50", "--set", "subscribers=0", "--remap", "poses=live/poses", static_cast<char*>(nullptr));
      _exit(127);
    }
  }
  ~LiveSource() {
    kill(pid_, SIGTERM);
    waitpid(pid_, nullptr, 0);
  }

 private:
  pid_t pid_;
};

TEST(TopicTools, ListEchoAndHzSeeALiveTopic) {
  const auto o = daf::test::isolated_options();
  LiveSource source;
  const std::string topic = o.topic_prefix + "live/poses";

  const auto list = daf::test::run_process({kBin + "/dafctl", "topic", "list", "--wait", "3"}, 30);
  ASSERT_EQ(list.exit_code, 0) << list.output;
  EXPECT_NE(list.output.find(topic + "  daf_msgs::Pose2D  (1 writer, 0 readers)"), std::string::npos) << list.output;
  EXPECT_NE(list.output.find(o.topic_prefix + "health  daf_msgs::ComponentHealth"), std::string::npos) << list.output;

  const auto echo = daf::test::run_process(
      {kBin + "/dafctl", "topic", "echo", topic, "--json", "--count", "3", "--timeout", "20"}, 30);
  ASSERT_EQ(echo.exit_code, 0) << echo.output;
  std::stringstream lines(echo.output);
  int n = 0;
  std::uint32_t last_seq = 0;
  for (std::string line; std::getline(lines, line);) {
    if (line.empty() || line[0] != '{') continue;
    const auto j = nlohmann::json::parse(line);
    const auto seq = j["header"]["seq"].get<std::uint32_t>();
    EXPECT_DOUBLE_EQ(j["x"].get<double>(), seq * 0.25);  // the probe pattern
    if (n > 0) {
      EXPECT_GT(seq, last_seq);
    }
    last_seq = seq;
    ++n;
  }
  EXPECT_EQ(n, 3) << echo.output;

  const auto yaml = daf::test::run_process({kBin + "/dafctl", "topic", "echo", topic, "--count", "1", "--timeout", "20"}, 30);
  ASSERT_EQ(yaml.exit_code, 0) << yaml.output;
  EXPECT_NE(yaml.output.find("frame_id: world"), std::string::npos) << yaml.output;

  const auto hz = daf::test::run_process({kBin + "/dafctl", "topic", "hz", topic, "--window", "2", "--timeout", "4.5"}, 30);
  ASSERT_EQ(hz.exit_code, 0) << hz.output;
  const auto at = hz.output.rfind("rate ");
  ASSERT_NE(at, std::string::npos) << hz.output;
  const double rate = std::stod(hz.output.substr(at + 5));
  EXPECT_NEAR(rate, 50.0, 10.0) << hz.output;

  const auto missing = daf::test::run_process({kBin + "/dafctl", "topic", "echo", "no/such/topic", "--timeout", "1"}, 30);
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.output.find("topic 'no/such/topic': no writer found"), std::string::npos) << missing.output;
}

}  // namespace
