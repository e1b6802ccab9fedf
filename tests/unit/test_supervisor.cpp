// Supervisor behaviour with small /bin/sh scripts as components. The
// supervisor runs in the test process with its output sent to a file; scripts
// signal it through $PPID, so no test depends on sleeps racing each other.
#include <fcntl.h>
#include <sys/file.h>
#include <sys/mman.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "launch_file.hpp"
#include "shm_cleanup.hpp"
#include "supervisor.hpp"

namespace daf::launch {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

class SupervisorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = (fs::path(::testing::TempDir()) / "daf_supervisor_XXXXXX").string();
    ASSERT_NE(mkdtemp(pattern.data()), nullptr);
    dir_ = pattern;
    spec_.file = (dir_ / "test.yaml").string();
    spec_.stop_timeout_s = 5.0;
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  fs::path path(const std::string& name) const { return dir_ / name; }

  // Adds a component running `body` as a /bin/sh script.
  ComponentSpec& add(const std::string& name, const std::string& body) {
    const fs::path script = path(name + ".sh");
    std::ofstream(script) << "#!/bin/sh\n" << body << "\n";
    fs::permissions(script, fs::perms::owner_all);
    ComponentSpec c;
    c.name = name;
    c.executable = script.string();
    spec_.components.push_back(c);
    return spec_.components.back();
  }

  // Runs the supervisor to the end; returns its exit code, fills out_ and seconds_.
  int run() {
    const auto fds_before = open_fds();
    const std::string log = path("out.log").string();
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    EXPECT_GE(fd, 0);
    SupervisorOptions options = options_;
    options.output_fd = fd;
    const auto start = std::chrono::steady_clock::now();
    const int code = Supervisor(spec_, options).run();
    seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    close(fd);
    out_ = read(log);
    EXPECT_EQ(open_fds(), fds_before) << "the supervisor leaked file descriptors";
    return code;
  }

  static std::size_t open_fds() {
    std::size_t n = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator("/proc/self/fd")) ++n;
    return n;
  }

  static std::string read(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  }

  static int count_lines(const std::string& text) {
    return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
  }

  // Members of a process group still alive (zombies do not count: an orphan
  // is reaped by whoever adopted it, whenever that gets to it).
  static int live_members(pid_t pgid) {
    int live = 0;
    std::error_code ec;
    for (fs::directory_iterator it("/proc", ec), end; !ec && it != end; it.increment(ec)) {
      const std::string stat = read(it->path() / "stat");
      const auto paren = stat.rfind(')');
      if (paren == std::string::npos) continue;
      std::istringstream fields(stat.substr(paren + 1));
      char state = 0;
      long ppid = 0, pgrp = 0;
      if (fields >> state >> ppid >> pgrp && pgrp == pgid && state != 'Z' && state != 'X') ++live;
    }
    return live;
  }

  // A process we supervised is reaped, and nothing of its group lives on.
  static void expect_gone(pid_t pid) {
    errno = 0;
    EXPECT_EQ(kill(pid, 0), -1) << "pid " << pid << " still exists";
    EXPECT_EQ(errno, ESRCH);
    // SIGKILL is delivered asynchronously: allow a moment for the group to die.
    int live = 0;
    for (int i = 0; i < 200 && (live = live_members(pid)) > 0; ++i) usleep(10000);
    EXPECT_EQ(live, 0) << "group " << pid << " still has live members";
  }

  pid_t read_pid(const std::string& name) const {
    return static_cast<pid_t>(std::stol(read(path(name))));
  }

  // Waits for the sibling to have written its pid file, so it is surely running.
  std::string wait_for(const std::string& name) const {
    return "while [ ! -s " + path(name).string() + " ]; do sleep 0.01; done";
  }

  fs::path dir_;
  LaunchSpec spec_;
  SupervisorOptions options_ = [] {
    SupervisorOptions o;
    o.shm_clean_command = "";  // never touch the machine's real shared memory
    return o;
  }();
  std::string out_;
  double seconds_ = 0;
};

TEST_F(SupervisorTest, PrefixesEveryLineAndSetsEnvironment) {
  spec_.domain_id = 17;
  spec_.topic_prefix = "demo/";
  spec_.transport = "lan";
  spec_.frame_bytes = 65536;
  ComponentSpec& c = add("talker",
                         "echo hello\n"
                         "echo oops >&2\n"
                         "printf 'par'; sleep 0.05; printf 'tial\\n'\n"
                         "echo \"env $DAF_DOMAIN_ID $DAF_TOPIC_PREFIX $DAF_TRANSPORT $DAF_COMPONENT_NAME $DAF_FRAME_BYTES $FOO\"\n"
                         "echo \"args $*\"\n"
                         "printf 'no newline'");
  c.env = {{"FOO", "bar"}};
  c.params = {{"a", "1"}};
  c.remap = {{"frames", "/cam"}};
  c.args = {"-v"};
  EXPECT_EQ(run(), 0);
  EXPECT_THAT(out_, HasSubstr("[talker] hello\n"));
  EXPECT_THAT(out_, HasSubstr("[talker] oops\n"));
  EXPECT_THAT(out_, HasSubstr("[talker] partial\n"));
  EXPECT_THAT(out_, HasSubstr("[talker] env 17 demo/ lan talker 65536 bar\n"));
  EXPECT_THAT(out_, HasSubstr("[talker] args --name talker --set a=1 --remap frames=/cam -v\n"));
  EXPECT_THAT(out_, HasSubstr("[talker] no newline\n[launch] talker exited with code 0\n"));
  // Every line carries a prefix.
  std::istringstream lines(out_);
  for (std::string line; std::getline(lines, line);)
    EXPECT_TRUE(line.rfind("[talker] ", 0) == 0 || line.rfind("[launch] ", 0) == 0) << line;
}

TEST_F(SupervisorTest, RestartsOnFailureWithBackoffThenGivesUp) {
  ComponentSpec& c = add("flaky", "echo run >> " + path("runs").string() + "\nexit 3");
  c.restart = RestartPolicy::OnFailure;
  c.max_restarts = 2;
  c.backoff_s = 0.05;
  EXPECT_EQ(run(), 1);
  EXPECT_EQ(count_lines(read(path("runs"))), 3);
  EXPECT_THAT(out_, HasSubstr("[launch] flaky exited with code 3; restarting in 0.05 s (1/2)\n"));
  EXPECT_THAT(out_, HasSubstr("[launch] flaky exited with code 3; restarting in 0.1 s (2/2)\n"));
  EXPECT_THAT(out_, HasSubstr("[launch] flaky exited with code 3; no restarts left; it is required, stopping"));
  EXPECT_GE(seconds_, 0.15);
}

TEST_F(SupervisorTest, SuccessIsNotRestarted) {
  const std::string runs = path("runs").string();
  ComponentSpec& c = add("once", "echo run >> " + runs + "\n[ $(wc -l < " + runs + ") -ge 2 ] && exit 0\nexit 5");
  c.restart = RestartPolicy::OnFailure;
  c.backoff_s = 0.01;
  EXPECT_EQ(run(), 0);
  EXPECT_EQ(count_lines(read(path("runs"))), 2);
  EXPECT_THAT(out_, HasSubstr("once exited with code 5; restarting in 0.01 s (1/3)"));
  EXPECT_THAT(out_, HasSubstr("[launch] once exited with code 0\n"));
}

// A restarted component starts with the environment of its first start, its
// own env: entries included (the ablation of tools/restart_stress.sh sets
// DAF_PARTICIPANT_ID there).
TEST_F(SupervisorTest, ARestartKeepsTheComponentsOwnEnvironment) {
  const std::string seen = path("seen").string();
  const std::string body = "echo \"${DAF_PARTICIPANT_ID:-unset}\" >> " + seen + "\n[ $(wc -l < " + seen + ") -ge 2 ] && exit 0\nexit 1";
  ComponentSpec& own = add("own", body);
  own.restart = RestartPolicy::OnFailure;
  own.backoff_s = 0.01;
  own.env = {{"DAF_PARTICIPANT_ID", "fastdds"}};
  EXPECT_EQ(run(), 0);
  EXPECT_EQ(read(path("seen")), "fastdds\nfastdds\n");
}

TEST_F(SupervisorTest, NeverPolicyWithoutRequiredGoesOn) {
  add("optional", "exit 2").required = false;
  add("worker", "sleep 0.2; echo finished");
  EXPECT_EQ(run(), 0);
  EXPECT_THAT(out_, HasSubstr("[launch] optional exited with code 2; not required, continuing\n"));
  EXPECT_THAT(out_, HasSubstr("[worker] finished\n"));
}

TEST_F(SupervisorTest, RequiredFailureStopsSiblings) {
  add("sibling", "echo $$ > " + path("sibling.pid").string() + "\nsleep 30");
  add("broken", wait_for("sibling.pid") + "\nexit 4");
  EXPECT_EQ(run(), 1);
  EXPECT_LT(seconds_, 4.0);
  EXPECT_THAT(out_, HasSubstr("[launch] broken exited with code 4; it is required, stopping the launch\n"));
  EXPECT_THAT(out_, HasSubstr("[launch] sibling was killed by signal 15"));
  expect_gone(read_pid("sibling.pid"));
}

TEST_F(SupervisorTest, ExecFailureCountsAsFailure) {
  const fs::path bad = path("bad.sh");
  add("bad", "");
  std::ofstream(bad) << "#!/nonexistent/interpreter\n";
  EXPECT_EQ(run(), 1);
  EXPECT_THAT(out_, HasSubstr("[bad] cannot execute " + bad.string()));
  EXPECT_THAT(out_, HasSubstr("[launch] bad exited with code 127; it is required"));
}

TEST_F(SupervisorTest, ShutdownOnExitPropagatesExitCode) {
  add("sibling", "echo $$ > " + path("sibling.pid").string() + "\nsleep 30");
  add("main", wait_for("sibling.pid") + "\nexit 7").shutdown_on_exit = true;
  EXPECT_EQ(run(), 7);
  EXPECT_LT(seconds_, 4.0);
  EXPECT_THAT(out_, HasSubstr("[launch] main exited with code 7; stopping the launch (shutdown_on_exit)\n"));
  expect_gone(read_pid("sibling.pid"));
}

TEST_F(SupervisorTest, ShutdownOnExitBySignalGives128PlusSignal) {
  add("main", "kill -USR1 $$").shutdown_on_exit = true;
  EXPECT_EQ(run(), 128 + SIGUSR1);
}

TEST_F(SupervisorTest, ShutdownOnExitWithSuccessStopsOthersWithZero) {
  add("sibling", "echo $$ > " + path("sibling.pid").string() + "\nsleep 30");
  add("main", wait_for("sibling.pid")).shutdown_on_exit = true;
  EXPECT_EQ(run(), 0);
  expect_gone(read_pid("sibling.pid"));
}

TEST_F(SupervisorTest, SigtermStopsChildrenWithinTimeout) {
  add("sibling", "echo $$ > " + path("sibling.pid").string() + "\nsleep 30");
  add("trigger", wait_for("sibling.pid") + "\nkill -TERM $PPID\nsleep 30");
  EXPECT_EQ(run(), 0);
  EXPECT_LT(seconds_, spec_.stop_timeout_s);
  EXPECT_THAT(out_, HasSubstr("[launch] received SIGTERM; stopping\n"));
  expect_gone(read_pid("sibling.pid"));
  // The test process got its signal handling back.
  sigset_t mask;
  pthread_sigmask(SIG_SETMASK, nullptr, &mask);
  EXPECT_FALSE(sigismember(&mask, SIGTERM));
  EXPECT_FALSE(sigismember(&mask, SIGCHLD));
}

TEST_F(SupervisorTest, ChildIgnoringSigtermIsKilledAfterTimeout) {
  spec_.stop_timeout_s = 0.3;
  add("stubborn", "trap '' TERM\necho $$ > " + path("stubborn.pid").string() +
                      "\nkill -INT $PPID\nwhile :; do sleep 0.05; done");
  EXPECT_EQ(run(), 1);  // not a clean stop
  EXPECT_GE(seconds_, 0.3);
  EXPECT_LT(seconds_, 3.0);
  EXPECT_THAT(out_, HasSubstr("[launch] received SIGINT; stopping\n"));
  EXPECT_THAT(out_, HasSubstr("[launch] stubborn did not stop within 0.3 s; sending SIGKILL\n"));
  EXPECT_THAT(out_, HasSubstr("[launch] stubborn was killed by signal 9"));
  expect_gone(read_pid("stubborn.pid"));
}

TEST_F(SupervisorTest, SecondSigintKillsAtOnce) {
  spec_.stop_timeout_s = 20;
  // The forwarded SIGTERM triggers the second SIGINT: no timing involved.
  add("stubborn", "trap 'kill -INT $PPID' TERM\nkill -INT $PPID\nwhile :; do sleep 1 & wait $!; done");
  EXPECT_EQ(run(), 1);
  EXPECT_LT(seconds_, 5.0);
  EXPECT_THAT(out_, HasSubstr("[launch] received SIGINT again; killing everything now\n"));
  EXPECT_THAT(out_, Not(HasSubstr("did not stop within")));
}

TEST_F(SupervisorTest, AllEndingNormallyExitsZero) {
  add("a", "echo one");
  add("b", "echo two").restart = RestartPolicy::OnFailure;
  EXPECT_EQ(run(), 0);
  EXPECT_THAT(out_, HasSubstr("[a] one\n"));
  EXPECT_THAT(out_, HasSubstr("[b] two\n"));
  EXPECT_THAT(out_, HasSubstr("[launch] all components have ended; exit code 0\n"));
}

TEST_F(SupervisorTest, LeftoverProcessesOfAnExitedChildAreKilled) {
  add("parent", "sleep 30 &\necho $$ > " + path("parent.pid").string());
  add("waiter", wait_for("parent.pid") + "\nsleep 0.1");
  EXPECT_EQ(run(), 0);
  expect_gone(read_pid("parent.pid"));  // the backgrounded sleep went with it
}

TEST_F(SupervisorTest, ColorsPrefixesOnRequest) {
  options_.color = true;
  add("talker", "echo hello");
  EXPECT_EQ(run(), 0);
  EXPECT_THAT(out_, HasSubstr("[talker]\033[0m hello\n"));
  EXPECT_THAT(out_, HasSubstr("[launch]\033[0m talker exited with code 0\n"));
}

TEST_F(SupervisorTest, RunsCleanCommandAfterChildrenEnded) {
  const fs::path cleaner = path("cleaner");
  std::ofstream(cleaner) << "#!/bin/sh\n[ -e " << path("child.done").string() << " ] && echo \"$1\" > "
                         << path("cleaned").string() << "\necho noise\n";
  fs::permissions(cleaner, fs::perms::owner_all);
  options_.shm_clean_command = cleaner.string() + " shm-arg";
  add("child", "sleep 0.1; touch " + path("child.done").string());
  EXPECT_EQ(run(), 0);
  EXPECT_EQ(read(path("cleaned")), "shm-arg\n");
  EXPECT_THAT(out_, Not(HasSubstr("noise")));  // its output is dropped
}

TEST_F(SupervisorTest, MissingCleanProgramIsSkipped) {
  options_.shm_clean_command = "daf_no_such_cleaner shm clean";
  add("child", "exit 0");
  EXPECT_EQ(run(), 0);
}

}  // namespace
}  // namespace daf::launch

// Port files of a domain left behind by a killed process: removed when no
// one maps them or holds their lock; other domains' ports and held ones stay.
TEST(ShmCleanup, RemovesOnlyUnusedPortsOfTheDomain) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("shm_cleanup_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const auto touch = [&](const std::string& f) { std::ofstream(dir / f) << "x"; };
  // Domain 3: ports 8150..8399. 8160 is orphaned (no lock file, as after kill -9), 8161 has a free lock, 8162 a held one.
  for (const char* f : {"fastrtps_port8160", "sem.fastrtps_port8160_mutex", "fastrtps_port8161", "fastrtps_port8161_el",
                        "sem.fastrtps_port8161_mutex", "fastrtps_port8162", "fastrtps_port8162_el", "fastrtps_port7410",
                        "fastrtps_port8400", "fastrtps_0123456789abcdef"})
    touch(f);
  const int held = ::open((dir / "fastrtps_port8162_el").c_str(), O_RDONLY);
  ASSERT_GE(held, 0);
  ASSERT_EQ(::flock(held, LOCK_EX), 0);
  auto removed = daf::launch::remove_unused_domain_ports(3, dir.string());
  std::sort(removed.begin(), removed.end());
  EXPECT_EQ(removed, (std::vector<std::string>{"fastrtps_port8160", "fastrtps_port8161", "fastrtps_port8161_el",
                                               "sem.fastrtps_port8160_mutex", "sem.fastrtps_port8161_mutex"}));
  for (const char* f : {"fastrtps_port8162", "fastrtps_port8162_el", "fastrtps_port7410", "fastrtps_port8400", "fastrtps_0123456789abcdef"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  ::close(held);
  fs::remove_all(dir);
}

// Data-sharing files of killed endpoints: removed when old and unmapped; a
// mapped one (a live endpoint's) and a fresh one (being created) stay.
TEST(ShmCleanup, RemovesOnlyOldUnmappedDataSharingFiles) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("shm_sharing_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const auto touch = [&](const std::string& f, bool old) {
    std::ofstream(dir / f) << std::string(4096, 'x');
    if (old) fs::last_write_time(dir / f, fs::file_time_type::clock::now() - std::chrono::minutes(5));
  };
  touch("fast_datasharing_01.0f.aa_0.0.1.3", true);   // orphaned
  touch("fast_datasharing_01.0f.bb_0.0.1.3", true);   // mapped below
  touch("fast_datasharing_01.0f.cc_0.0.1.3", false);  // fresh
  touch("fastrtps_port7410", true);                   // not data-sharing's
  const int fd = ::open((dir / "fast_datasharing_01.0f.bb_0.0.1.3").c_str(), O_RDONLY);
  ASSERT_GE(fd, 0);
  void* map = ::mmap(nullptr, 4096, PROT_READ, MAP_SHARED, fd, 0);
  ASSERT_NE(map, MAP_FAILED);
  const auto removed = daf::launch::remove_unused_datasharing_files(dir.string(), 10.0);
  EXPECT_EQ(removed, std::vector<std::string>{"fast_datasharing_01.0f.aa_0.0.1.3"});
  for (const char* f : {"fast_datasharing_01.0f.bb_0.0.1.3", "fast_datasharing_01.0f.cc_0.0.1.3", "fastrtps_port7410"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  ::munmap(map, 4096);
  ::close(fd);
  fs::remove_all(dir);
}
