// RGB-D frames by Fast DDS data-sharing (NodeOptions::frame_bytes and the
// "frames" profile) between two Nodes of this process: separate
// DomainParticipants, which share memory as two processes do. Whether a
// writer and a reader really share is read off /dev/shm, where Fast DDS
// keeps a data-sharing writer's pool and a data-sharing reader's
// notifications in files named after their GUIDs.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "daf/runtime/errors.hpp"
#include "daf/runtime/node.hpp"
#include "support/test_domain.hpp"

namespace {

using namespace std::chrono_literals;
using daf::runtime::Node;
using daf::runtime::NodeOptions;

constexpr std::uint32_t kBound = 1 << 20;

daf_msgs::RgbdFrame frame(std::uint32_t seq, int side, bool labels) {
  daf_msgs::RgbdFrame f;
  f.header().seq(seq);
  f.header().frame_id("head_camera");
  f.width(static_cast<std::uint32_t>(side));
  f.height(static_cast<std::uint32_t>(side));
  f.intrinsics().fx(side / 2.0);
  f.intrinsics().fy(side / 2.0);
  f.intrinsics().cx(side / 2.0);
  f.intrinsics().cy(side / 2.0);
  f.camera_pose().qw(1.0);
  const std::size_t n = static_cast<std::size_t>(side) * static_cast<std::size_t>(side);
  f.rgb().resize(3 * n);
  f.depth().resize(n);
  for (std::size_t i = 0; i < 3 * n; ++i) f.rgb()[i] = static_cast<std::uint8_t>(i * 7 + seq);
  for (std::size_t i = 0; i < n; ++i) f.depth()[i] = 0.25f + 1e-4f * static_cast<float>((i + seq) % 50000);
  if (labels) {
    f.category().resize(n);
    f.instance().resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      f.category()[i] = static_cast<std::uint8_t>(i % 23);
      f.instance()[i] = static_cast<std::uint16_t>(i % 1001);
    }
  }
  return f;
}

NodeOptions with_bound(NodeOptions o, std::uint32_t bytes, const std::string& transport = "loopback") {
  o.frame_bytes = bytes;
  o.transport = transport;
  return o;
}

// Fast DDS's data-sharing file of an endpoint: fast_datasharing_<prefix>_<entity>.
bool has_sharing_file(const eprosima::fastrtps::rtps::GUID_t& guid) {
  std::ostringstream name;
  name << "fast_datasharing_" << guid.guidPrefix << "_" << guid.entityId;
  return std::filesystem::exists("/dev/shm/" + name.str());
}

TEST(FrameSharing, AFrameArrivesWholeBySharedMemory) {
  const auto o = with_bound(daf::test::isolated_options(), kBound);
  Node a(o), b(o);
  auto pub = a.make_publisher<daf_msgs::RgbdFrame>("rgbd", "frames");
  auto sub = b.make_subscriber<daf_msgs::RgbdFrame>("rgbd", "frames");
  ASSERT_TRUE(pub->wait_for_subscribers(1, 10s));
  ASSERT_TRUE(sub->wait_for_publishers(1, 10s));
  EXPECT_TRUE(has_sharing_file(pub->writer().guid()));
  EXPECT_TRUE(has_sharing_file(sub->reader().guid()));
  // Latched: the reader that matched after the write still gets it.
  const auto sent = frame(5, 256, true);
  ASSERT_TRUE(pub->publish(sent));
  auto got = sub->take(10s);
  ASSERT_TRUE(got.has_value());
  EXPECT_TRUE(*got == sent);
  // A second, different frame replaces it.
  const auto next = frame(6, 256, false);
  ASSERT_TRUE(pub->publish(next));
  got = sub->take(10s);
  ASSERT_TRUE(got.has_value());
  EXPECT_TRUE(*got == next);
  EXPECT_TRUE(got->category().empty());
}

TEST(FrameSharing, ALateReaderGetsTheLastFrame) {
  const auto o = with_bound(daf::test::isolated_options(), kBound);
  Node a(o);
  auto pub = a.make_publisher<daf_msgs::RgbdFrame>("rgbd", "frames");
  ASSERT_TRUE(pub->publish(frame(1, 64, false)));
  ASSERT_TRUE(pub->publish(frame(2, 64, false)));
  Node b(o);
  auto sub = b.make_subscriber<daf_msgs::RgbdFrame>("rgbd", "frames");
  auto got = sub->take(10s);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->header().seq(), 2u);
  EXPECT_TRUE(has_sharing_file(sub->reader().guid()));
}

// Without a bound, on a transport without shared memory, on another
// profile, or with one side only able to share (an outside simulator, a
// tool reading the frames), frames go through the transport, and arrive.
TEST(FrameSharing, OnlyTwoBoundFramesEndsOnSharedMemoryShare) {
  struct Case {
    std::uint32_t writer_bound, reader_bound;
    std::string transport, writer_profile, reader_profile;
  };
  const Case cases[] = {{0, 0, "loopback", "frames", "frames"},         {kBound, kBound, "udp", "frames", "frames"},
                        {kBound, kBound, "loopback", "latched", "latched"}, {0, kBound, "loopback", "latched", "frames"},
                        {kBound, 0, "loopback", "frames", "latched"}};
  int n = 0;
  for (const auto& c : cases) {
    SCOPED_TRACE(std::to_string(c.writer_bound) + " " + std::to_string(c.reader_bound) + " " + c.transport + " " +
                 c.writer_profile + " " + c.reader_profile);
    const auto o = daf::test::isolated_options();
    Node a(with_bound(o, c.writer_bound, c.transport)), b(with_bound(o, c.reader_bound, c.transport));
    const std::string topic = "rgbd_" + std::to_string(++n);
    auto pub = a.make_publisher<daf_msgs::RgbdFrame>(topic, c.writer_profile);
    auto sub = b.make_subscriber<daf_msgs::RgbdFrame>(topic, c.reader_profile);
    ASSERT_TRUE(pub->wait_for_subscribers(1, 10s));
    EXPECT_FALSE(has_sharing_file(pub->writer().guid()) && has_sharing_file(sub->reader().guid()));
    const auto sent = frame(3, 128, true);
    ASSERT_TRUE(pub->publish(sent));
    auto got = sub->take(10s);
    ASSERT_TRUE(got.has_value());
    EXPECT_TRUE(*got == sent);
  }
}

// 300 x 300 RGB8 + depth is 630 000 bytes of image; the bound below is
// smaller: the frame is refused, named, and the publisher goes on.
TEST(FrameSharing, AFrameLargerThanTheBoundIsRefusedAndTheNextGoes) {
  const auto o = with_bound(daf::test::isolated_options(), 600000);
  Node a(o), b(o);
  auto pub = a.make_publisher<daf_msgs::RgbdFrame>("rgbd", "frames");
  auto sub = b.make_subscriber<daf_msgs::RgbdFrame>("rgbd", "frames");
  ASSERT_TRUE(pub->wait_for_subscribers(1, 10s));
  const auto big = frame(1, 300, false);
  ASSERT_GT(daf::runtime::serialized_bytes(big), 600000u);
  EXPECT_FALSE(pub->publish(big));
  const auto small = frame(2, 200, false);
  ASSERT_LE(daf::runtime::serialized_bytes(small), 600000u);
  ASSERT_TRUE(pub->publish(small));
  auto got = sub->take(10s);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->header().seq(), 2u);
  EXPECT_FALSE(sub->take(200ms).has_value());
}

// The serialized size the bound is compared with, by hand (XCDR1, offsets
// after the 4 bytes of encapsulation): the header at 0 (8 stamp, 4 + 12
// "head_camera\0", 8 episode, 4 seq: 36 bytes), the sizes at 36, 4 bytes of
// padding so that the intrinsics' doubles start at 48, the pose at 80, then
// each sequence's 4-byte length and elements (all already aligned here).
TEST(FrameSharing, SerializedBytesCountsTheWire) {
  const auto f = frame(1, 10, true);
  const std::size_t expected = 4 + 36 + 8 + 4 + 32 + 56 + (4 + 300) + (4 + 400) + (4 + 100) + (4 + 200);
  ASSERT_EQ(expected, 1156u);
  EXPECT_EQ(daf::runtime::serialized_bytes(f), expected);
}

TEST(FrameSharing, FrameBytesIsChecked) {
  setenv("DAF_FRAME_BYTES", "100", 1);
  try {
    NodeOptions::from_environment("n");
    ADD_FAILURE() << "no error for 100 bytes";
  } catch (const daf::config::ConfigError& e) {
    EXPECT_STREQ(e.what(), "DAF_FRAME_BYTES: 100 is neither 0 (no data-sharing) nor in 4096..67108864 bytes");
  }
  setenv("DAF_FRAME_BYTES", "1MB", 1);
  EXPECT_THROW(NodeOptions::from_environment("n"), daf::config::ConfigError);
  setenv("DAF_FRAME_BYTES", "1048576", 1);
  EXPECT_EQ(NodeOptions::from_environment("n").frame_bytes, 1048576u);
  unsetenv("DAF_FRAME_BYTES");
  EXPECT_EQ(NodeOptions::from_environment("n").frame_bytes, 0u);
  NodeOptions o;
  o.frame_bytes = 100u << 20;
  EXPECT_THROW(o.validate(), daf::config::ConfigError);
}

}  // namespace
