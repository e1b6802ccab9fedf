// The vision_mapper process with oracle segmentation: frames of a simulated
// episode in, maps out, equal to the library's own fusion of the same
// frames; bad frames (NaN depth, buffers that disagree with the sizes, a
// broken pose) are dropped with a ComponentHealth error and leave the maps
// as they were.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>

#include "daf/runtime/messages.hpp"
#include "daf/runtime/node.hpp"
#include "daf/runtime/publisher.hpp"
#include "daf/runtime/subscriber.hpp"
#include "daf/sim/episode.hpp"
#include "daf/vision/top_down_map.hpp"
#include "support/process.hpp"
#include "support/test_domain.hpp"

namespace {

using namespace std::chrono_literals;

pid_t spawn(const std::string& exe, const std::vector<std::string>& args) {
  return daf::test::spawn_process(std::string(DAF_BIN_DIR) + "/" + exe, args);
}

daf_msgs::RgbdFrame to_message(const daf::sim::Episode& ep, std::uint32_t seq) {
  const auto& v = ep.view();
  const auto& cam = ep.config().camera;
  daf_msgs::RgbdFrame f;
  f.header().episode_id(ep.plan().episode_id);
  f.header().seq(seq);
  f.header().frame_id("head_camera");
  f.width(static_cast<std::uint32_t>(v.width));
  f.height(static_cast<std::uint32_t>(v.height));
  f.intrinsics().fx(cam.fx());
  f.intrinsics().fy(cam.fy());
  f.intrinsics().cx(cam.cx());
  f.intrinsics().cy(cam.cy());
  const auto p = ep.camera();
  const auto q = p.quaternion();
  f.camera_pose().x(p.position.x());
  f.camera_pose().y(p.position.y());
  f.camera_pose().z(p.position.z());
  f.camera_pose().qw(q.w());
  f.camera_pose().qx(q.x());
  f.camera_pose().qy(q.y());
  f.camera_pose().qz(q.z());
  f.rgb(v.rgb);
  f.depth(v.depth);
  f.category(v.category);
  f.instance(v.instance);
  return f;
}

void integrate(daf::vision::TopDownMap& m, const daf::sim::Episode& ep) {
  const auto& v = ep.view();
  const auto& c = ep.config().camera;
  const auto p = ep.camera();
  m.integrate({v.width, v.height, v.depth.data()}, {c.fx(), c.fy(), c.cx(), c.cy()}, {p.position, p.quaternion()}, v.category.data());
}

template <class T>
std::optional<T> take_seq(daf::runtime::Subscriber<T>& sub, std::uint32_t seq, std::chrono::seconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline)
    if (auto m = sub.take(200ms); m && m->header().seq() == seq) return m;
  return std::nullopt;
}

TEST(VisionMapper, FusesFramesLikeTheLibraryAndDropsBadOnes) {
  const auto options = daf::test::isolated_options();
  const pid_t pid = spawn("daf_vision_mapper", {"--set", "segmentation=oracle", "--set", "health_period=0.2"});
  daf::runtime::Node node(options);
  auto frames = node.make_publisher<daf_msgs::RgbdFrame>("rgbd", "latched");
  auto occ = node.make_subscriber<daf_msgs::OccupancyGrid>("occupancy", "latched");
  auto sem = node.make_subscriber<daf_msgs::SemanticGrid>("semantic", "latched");
  auto cands = node.make_subscriber<daf_msgs::ObjectCandidates>("candidates", "latched");
  auto health = node.make_subscriber<daf_msgs::ComponentHealth>("health", "latched");
  ASSERT_TRUE(frames->wait_for_subscribers(1, 30s)) << "vision_mapper did not come up";

  const auto world = daf::sim::EpisodeWorld::load(std::string(DAF_SOURCE_DIR) + "/config/sim", {"kitchen", "study"});
  daf::sim::Episode ep(world, daf::sim::EpisodeConfig{}, 3, 0);
  daf::vision::TopDownMap twin({}, {ep.camera().position.x(), ep.camera().position.y()});
  std::uint32_t seq = 0;
  auto step = [&] {
    ASSERT_TRUE(frames->publish(to_message(ep, seq)));
    integrate(twin, ep);
    const auto o = take_seq(*occ, seq, 20s);
    ASSERT_TRUE(o) << "no occupancy grid for frame " << seq;
    EXPECT_EQ(o->cells(), twin.occupancy_cells()) << "frame " << seq;
    EXPECT_EQ(o->header().episode_id(), ep.plan().episode_id);
    EXPECT_NEAR(o->info().origin_x(), twin.origin().x(), 1e-9);
    const auto s = take_seq(*sem, seq, 10s);
    ASSERT_TRUE(s);
    EXPECT_EQ(s->category(), twin.semantic_cells());
    ASSERT_TRUE(take_seq(*cands, seq, 10s));
    ++seq;
    ep.act(daf::sim::Action::TurnLeft);
  };
  for (int k = 0; k < 4; ++k) step();

  // Bad frames: each is dropped and reported.
  auto nan_depth = to_message(ep, 100);
  nan_depth.depth()[1234] = std::nanf("");
  auto short_rgb = to_message(ep, 101);
  short_rgb.rgb().resize(short_rgb.rgb().size() - 3);
  auto bad_pose = to_message(ep, 102);
  bad_pose.camera_pose().qw(2.0);
  std::uint64_t errors = 0;
  for (const auto& [bad, why] : {std::pair{nan_depth, "depth"}, std::pair{short_rgb, "rgb"}, std::pair{bad_pose, "quaternion"}}) {
    ASSERT_TRUE(frames->publish(bad));
    bool reported = false;
    const auto deadline = std::chrono::steady_clock::now() + 15s;
    while (!reported && std::chrono::steady_clock::now() < deadline)
      if (auto h = health->take(300ms); h && h->errors() > errors) {
        errors = h->errors();
        EXPECT_NE(h->last_error().find(why), std::string::npos) << h->last_error();
        reported = true;
      }
    EXPECT_TRUE(reported) << "no health error for the bad " << why;
  }
  // The maps go on from the good frames alone.
  for (int k = 0; k < 2; ++k) step();
  EXPECT_EQ(kill(pid, 0), 0) << "vision_mapper died";
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
}

}  // namespace
