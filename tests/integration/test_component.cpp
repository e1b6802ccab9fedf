// A component process as its users see it: it reports bad input on
// ComponentHealth and keeps serving, and SIGTERM stops it cleanly.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>

#include "daf/runtime/node.hpp"
#include "support/process.hpp"
#include "support/test_domain.hpp"

namespace {

using namespace std::chrono_literals;

TEST(Component, ReportsBadMessagesOnHealthAndStopsCleanlyOnSigterm) {
  const auto options = daf::test::isolated_options();
  const double start = daf::test::now_epoch_s();
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string bin = std::string(DAF_BIN_DIR) + "/daf_probe_sink";
    execl(bin.c_str(), bin.c_str(), "--name", "sink_under_test", "--set", "frames=0", "--set", "audio=0", "--set",
          "poses=2", "--set", "timeout=60", "--set", "health_period=0.2", static_cast<char*>(nullptr));
    _exit(127);
  }
  daf::runtime::Node node(options);
  auto health = node.make_subscriber<daf_msgs::ComponentHealth>("health", "latched");
  auto poses = node.make_publisher<daf_msgs::Pose2D>("poses", "stream");
  ASSERT_TRUE(poses->wait_for_subscribers(1, 20s));

  daf_msgs::Pose2D bad;
  bad.x(std::nan(""));
  ASSERT_TRUE(poses->publish(bad));
  daf_msgs::Pose2D good;  // pose 0 of the probe pattern: the sink still takes it
  good.header().frame_id("world");
  ASSERT_TRUE(poses->publish(good));

  std::optional<daf_msgs::ComponentHealth> report;
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (std::chrono::steady_clock::now() < deadline) {
    auto h = health->take(1s);
    if (h && h->errors() > 0) {
      report = h;
      break;
    }
  }
  ASSERT_TRUE(report.has_value()) << "no ComponentHealth with an error";
  EXPECT_EQ(report->name(), "sink_under_test");
  EXPECT_EQ(report->pid(), pid);
  EXPECT_EQ(report->dropped_messages(), 1u);
  EXPECT_NE(report->last_error().find("x is not finite"), std::string::npos) << report->last_error();

  // Still serving: a later heartbeat comes, and the process is alive.
  EXPECT_TRUE(health->take(5s).has_value());
  EXPECT_EQ(kill(pid, 0), 0);

  ASSERT_EQ(kill(pid, SIGTERM), 0);
  int status = 0;
  const bool exited = daf::runtime::wait_until([&] { return waitpid(pid, &status, WNOHANG) == pid; }, 10s);
  if (!exited) kill(pid, SIGKILL);
  ASSERT_TRUE(exited) << "SIGTERM did not stop the component within 10 s";
  EXPECT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  const auto leaked = daf::test::leaked_shm_files(start);
  for (const auto& f : leaked) ADD_FAILURE() << "the stopped component left /dev/shm/" << f;
  health.reset();
  poses.reset();
}

}  // namespace
