// StepJoin (step_join.hpp): which steps its callback is called for, what a
// step sees of the other inputs, and how episodes, waits and stop behave,
// each case played by hand with its expected outcome written out.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <thread>
#include <vector>

#include "daf/runtime/messages.hpp"
#include "daf/runtime/step_join.hpp"

namespace {

using daf::runtime::StepJoin;
using namespace std::chrono_literals;

daf_msgs::Pose2D pose(std::uint64_t episode, std::uint32_t seq, double x = 0) {
  daf_msgs::Pose2D p;
  p.header().episode_id(episode);
  p.header().seq(seq);
  p.x(x);
  return p;
}

daf_msgs::EpisodeStart start(std::uint64_t episode) {
  daf_msgs::EpisodeStart s;
  s.header().episode_id(episode);
  s.max_found_claims(3);
  return s;
}

// The reports and the steps served, read from the test thread.
struct Log {
  std::mutex m;
  std::vector<std::string> reports;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> steps;
  void report(const std::string& r) {
    const std::lock_guard<std::mutex> l(m);
    reports.push_back(r);
  }
  std::size_t served() {
    const std::lock_guard<std::mutex> l(m);
    return steps.size();
  }
  bool reported(const std::string& what) {
    const std::lock_guard<std::mutex> l(m);
    for (const auto& r : reports)
      if (r.find(what) != std::string::npos) return true;
    return false;
  }
};

bool eventually(const std::function<bool()>& f) {
  for (int i = 0; i < 1000 && !f(); ++i) std::this_thread::sleep_for(5ms);
  return f();
}

TEST(StepJoin, EachMessageThatBecomesCurrentIsOneStep) {
  Log log;
  StepJoin join([&](const std::string& r) { log.report(r); }, [] { return false; });
  auto& trigger = join.latch<daf_msgs::Pose2D>("pose");
  join.run<daf_msgs::Pose2D>(trigger, [&](StepJoin::Step& s, const daf_msgs::Pose2D& p) {
    const std::lock_guard<std::mutex> l(log.m);
    log.steps.emplace_back(s.episode(), p.header().seq());
  });
  join.start(start(5));
  join.offer(trigger, pose(5, 0));
  ASSERT_TRUE(eventually([&] { return log.served() == 1; }));
  join.offer(trigger, pose(5, 0));  // the simulator resending its step: served again, the callback tells it by its seq
  ASSERT_TRUE(eventually([&] { return log.served() == 2; }));
  join.offer(trigger, pose(5, 1));
  ASSERT_TRUE(eventually([&] { return log.served() == 3; }));
  join.offer(trigger, pose(4, 9));  // an older episode: refused, no step
  join.offer(trigger, pose(5, 0));  // a stale step: refused, no step
  std::this_thread::sleep_for(100ms);
  join.stop();
  const std::vector<std::pair<std::uint64_t, std::uint32_t>> expected{{5, 0}, {5, 0}, {5, 1}};
  EXPECT_EQ(log.steps, expected);
  EXPECT_TRUE(log.reported("pose: of episode 4, older than the current 5"));
  EXPECT_TRUE(log.reported("pose: stale: step 0 after step 1 of episode 5"));
}

TEST(StepJoin, AnOlderEpisodeStartIsRefusedAndTheInputsStay) {
  Log log;
  StepJoin join([&](const std::string& r) { log.report(r); }, [] { return false; });
  auto& trigger = join.latch<daf_msgs::Pose2D>("pose");
  auto& side = join.latch<daf_msgs::Pose2D>("side");
  std::atomic<double> seen{-1};
  join.run<daf_msgs::Pose2D>(trigger, [&](StepJoin::Step& s, const daf_msgs::Pose2D&) {
    s.locked([&] {
      const auto* m = s.of(side);
      seen = m ? m->x() : -2;
      EXPECT_FALSE(s.superseded());
      ASSERT_NE(s.episode_start(), nullptr);
      EXPECT_EQ(s.episode_start()->max_found_claims(), 3);
    });
  });
  join.start(start(8));
  join.offer(side, pose(8, 0, 4.5));
  join.start(start(7));  // older: refused, episode 8 goes on with its side input
  join.offer(trigger, pose(8, 0));
  ASSERT_TRUE(eventually([&] { return seen == 4.5; }));
  join.stop();
  EXPECT_TRUE(log.reported("episode_start: episode 7 is older than the current 8"));
}

TEST(StepJoin, AMessageOfTheNextEpisodeBeforeItsStartIsSeenOnceItStarts) {
  Log log;
  StepJoin join([&](const std::string& r) { log.report(r); }, [] { return false; });
  auto& trigger = join.latch<daf_msgs::Pose2D>("pose");
  auto& side = join.latch<daf_msgs::Pose2D>("side");
  std::atomic<int> state{0};  // 1: the side input of the step's episode was seen in time
  join.run<daf_msgs::Pose2D>(trigger, [&](StepJoin::Step& s, const daf_msgs::Pose2D&) {
    state = s.wait(5.0, [&] { return s.of(side) != nullptr; }) ? 1 : 2;
  });
  join.start(start(1));
  join.offer(side, pose(2, 0, 1.0));     // episode 2 has not started: held aside
  join.offer(trigger, pose(2, 0));       // held aside too: no step yet
  std::this_thread::sleep_for(100ms);
  EXPECT_EQ(state, 0);
  join.start(start(2));                  // both become current: one step, which sees the side input
  ASSERT_TRUE(eventually([&] { return state != 0; }));
  EXPECT_EQ(state, 1);
  join.stop();
}

TEST(StepJoin, AWaitEndsAtItsTimeoutOrAtStop) {
  Log log;
  StepJoin join([&](const std::string& r) { log.report(r); }, [] { return false; });
  auto& trigger = join.latch<daf_msgs::Pose2D>("pose");
  auto& side = join.latch<daf_msgs::Pose2D>("side");
  std::atomic<int> outcome{0};
  std::atomic<double> waited{0};
  join.run<daf_msgs::Pose2D>(trigger, [&](StepJoin::Step& s, const daf_msgs::Pose2D& p) {
    const auto t0 = std::chrono::steady_clock::now();
    const bool got = s.wait(p.header().seq() == 0 ? 0.2 : 3600.0, [&] { return s.of(side) != nullptr; });
    waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    outcome = got ? 1 : 2;
  });
  join.offer(trigger, pose(0, 0));
  ASSERT_TRUE(eventually([&] { return outcome != 0; }));
  EXPECT_EQ(outcome, 2);
  EXPECT_GE(waited, 0.2);  // never before its timeout
  outcome = 0;
  join.offer(trigger, pose(0, 1));  // waits for an hour, unless stopped
  std::this_thread::sleep_for(100ms);
  join.stop();                      // returns only once the worker has ended
  EXPECT_EQ(outcome, 2);
}

TEST(StepJoin, TheShutdownOfTheComponentEndsTheWorker) {
  Log log;
  std::atomic<bool> shutdown{false};
  StepJoin join([&](const std::string& r) { log.report(r); }, [&] { return shutdown.load(); });
  auto& trigger = join.latch<daf_msgs::Pose2D>("pose");
  std::atomic<int> outcome{0};
  join.run<daf_msgs::Pose2D>(trigger, [&](StepJoin::Step& s, const daf_msgs::Pose2D&) {
    outcome = s.wait(3600.0, [] { return false; }) ? 1 : 2;
  });
  join.offer(trigger, pose(0, 0));
  std::this_thread::sleep_for(100ms);
  shutdown = true;
  ASSERT_TRUE(eventually([&] { return outcome != 0; }));
  EXPECT_EQ(outcome, 2);
  join.stop();
}

TEST(StepJoin, AStepThatThrowsIsReportedAndTheNextIsServed) {
  Log log;
  StepJoin join([&](const std::string& r) { log.report(r); }, [] { return false; });
  auto& trigger = join.latch<daf_msgs::Pose2D>("pose");
  auto& side = join.latch<daf_msgs::Pose2D>("side");
  join.run<daf_msgs::Pose2D>(trigger, [&](StepJoin::Step& s, const daf_msgs::Pose2D& p) {
    if (p.header().seq() == 0) (void)s.of(side);  // read without the lock: refused
    const std::lock_guard<std::mutex> l(log.m);
    log.steps.emplace_back(s.episode(), p.header().seq());
  });
  join.start(start(3));
  join.offer(trigger, pose(3, 0));
  ASSERT_TRUE(eventually([&] { return log.reported("pose seq 0 of episode 3: StepJoin::Step: an input read outside"); }));
  join.offer(trigger, pose(3, 1));
  ASSERT_TRUE(eventually([&] { return log.served() == 1; }));
  join.stop();
  EXPECT_EQ(log.steps.front().second, 1u);
}

}  // namespace
