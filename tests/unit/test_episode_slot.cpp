// EpisodeSlot (episode_slot.hpp): what a latched input keeps when stale,
// foreign and early messages arrive, checked case by case by hand.
#include <gtest/gtest.h>

#include "daf/runtime/episode_slot.hpp"
#include "daf/runtime/messages.hpp"

namespace {

using daf::runtime::EpisodeSlot;

daf_msgs::Pose2D pose(std::uint64_t episode, std::uint32_t seq, double x = 0) {
  daf_msgs::Pose2D p;
  p.header().episode_id(episode);
  p.header().seq(seq);
  p.x(x);
  return p;
}

TEST(EpisodeSlot, BeforeAnyEpisodeEveryMessageIsTaken) {
  EpisodeSlot<daf_msgs::Pose2D> slot;
  EXPECT_EQ(slot.offer(pose(7, 3)), "");
  EXPECT_EQ(slot.offer(pose(9, 0)), "");  // no episode known: a component started alone
  ASSERT_TRUE(slot.get());
  EXPECT_EQ(slot.get()->header().episode_id(), 9u);
}

TEST(EpisodeSlot, StaleStepIsRefusedAndKeepsTheCurrentOne) {
  EpisodeSlot<daf_msgs::Pose2D> slot;
  slot.start(5);
  EXPECT_EQ(slot.offer(pose(5, 4, 1.0)), "");
  const auto why = slot.offer(pose(5, 2, 9.0));
  EXPECT_NE(why.find("stale: step 2 after step 4 of episode 5"), std::string::npos) << why;
  EXPECT_DOUBLE_EQ(slot.get()->x(), 1.0);
  EXPECT_EQ(slot.offer(pose(5, 4, 2.0)), "");  // the same step again replaces (a restarted publisher)
  EXPECT_DOUBLE_EQ(slot.get()->x(), 2.0);
}

TEST(EpisodeSlot, OlderEpisodeIsRefusedAtOnce) {
  EpisodeSlot<daf_msgs::Pose2D> slot;
  slot.start(5);
  slot.offer(pose(5, 1, 1.0));
  const auto why = slot.offer(pose(3, 8, 9.0));
  EXPECT_NE(why.find("of episode 3, older than the current 5"), std::string::npos) << why;
  EXPECT_DOUBLE_EQ(slot.get()->x(), 1.0);
  EXPECT_EQ(slot.start(6), "");  // the older one was never held for 6
  EXPECT_FALSE(slot.get());
}

TEST(EpisodeSlot, NextEpisodeArrivingBeforeItsStartBecomesCurrentWhenItStarts) {
  EpisodeSlot<daf_msgs::Pose2D> slot;
  slot.start(5);
  slot.offer(pose(5, 9, 1.0));
  EXPECT_EQ(slot.offer(pose(6, 0, 2.0)), "");
  EXPECT_EQ(slot.offer(pose(6, 1, 3.0)), "");
  EXPECT_DOUBLE_EQ(slot.get()->x(), 1.0);  // held aside, not current
  EXPECT_EQ(slot.start(6), "");
  ASSERT_TRUE(slot.get());
  EXPECT_EQ(slot.get()->header().seq(), 1u);
  EXPECT_DOUBLE_EQ(slot.get()->x(), 3.0);
}

TEST(EpisodeSlot, AHeldMessageWhoseEpisodeNeverStartsIsDroppedAndSaid) {
  EpisodeSlot<daf_msgs::Pose2D> slot;
  slot.start(5);
  slot.offer(pose(5, 0, 1.0));
  EXPECT_EQ(slot.offer(pose(900, 0, 9.0)), "");  // forged future episode: held
  const auto replaced = slot.offer(pose(6, 0, 2.0));
  EXPECT_NE(replaced.find("dropped a message of episode 900, which never started"), std::string::npos) << replaced;
  EXPECT_EQ(slot.offer(pose(901, 0, 9.0)), "dropped a message of episode 6, which never started");
  const auto why = slot.start(6);
  EXPECT_NE(why.find("episode 901, which never started"), std::string::npos) << why;
  EXPECT_FALSE(slot.get());  // 6's own message was displaced by the forgery: nothing wrong is current
}

TEST(EpisodeSlot, VersionCountsEveryMessageMadeCurrent) {
  EpisodeSlot<daf_msgs::Pose2D> slot;
  slot.start(5);
  const auto v0 = slot.version();
  slot.offer(pose(5, 0));
  slot.offer(pose(5, 0));  // resent: current again, a new version
  EXPECT_EQ(slot.version(), v0 + 2);
  slot.offer(pose(3, 0));  // refused: no new version
  slot.offer(pose(6, 0));  // held: none either
  EXPECT_EQ(slot.version(), v0 + 2);
  slot.start(6);  // the held one becomes current
  EXPECT_EQ(slot.version(), v0 + 3);
}

TEST(EpisodeSlot, EpisodeStartsOnlyMoveForward) {
  using daf::runtime::refuse_episode_start;
  EXPECT_EQ(refuse_episode_start(std::nullopt, 1), "");
  EXPECT_EQ(refuse_episode_start(5, 5), "");
  EXPECT_EQ(refuse_episode_start(5, 6), "");
  EXPECT_EQ(refuse_episode_start(5, 4), "episode_start: episode 4 is older than the current 5");
}

}  // namespace
