// The runtime's Publisher/Subscriber between two Nodes of this process
// (separate DomainParticipants: the same discovery and transports as between
// processes, shared memory included).
#include <gtest/gtest.h>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <fstream>

#include "daf/runtime/errors.hpp"
#include "daf/runtime/node.hpp"
#include "daf/runtime/raw_writer.hpp"
#include "support/test_domain.hpp"

namespace {

using namespace std::chrono_literals;
using daf::runtime::Node;
using daf::runtime::NodeOptions;

daf_msgs::Pose2D pose(std::uint32_t seq, double x) {
  daf_msgs::Pose2D p;
  p.header().seq(seq);
  p.x(x);
  p.y(-x);
  p.yaw(0.5);
  return p;
}

TEST(PubSub, TypedRoundTripInOrder) {
  const auto o = daf::test::isolated_options();
  Node a(o), b(o);
  auto pub = a.make_publisher<daf_msgs::Pose2D>("poses", "stream");
  auto sub = b.make_subscriber<daf_msgs::Pose2D>("poses", "stream");
  ASSERT_TRUE(pub->wait_for_subscribers(1, 10s));
  ASSERT_TRUE(sub->wait_for_publishers(1, 10s));
  // The stream profile applies back-pressure (the reader keeps 16 untaken
  // samples), so publish from another thread while this one takes.
  std::atomic<int> failed{0};
  std::atomic<bool> stop{false};
  std::thread writer([&] {
    for (std::uint32_t i = 0; i < 200 && !stop; ++i) failed += pub->publish(pose(i, i * 0.5)) ? 0 : 1;
  });
  for (std::uint32_t i = 0; i < 200; ++i) {
    auto m = sub->take(5s);
    if (!m) {
      ADD_FAILURE() << "message " << i << " missing";
      stop = true;
      break;
    }
    EXPECT_EQ(m->header().seq(), i);
    EXPECT_DOUBLE_EQ(m->x(), i * 0.5);
    EXPECT_DOUBLE_EQ(m->y(), -(i * 0.5));
  }
  writer.join();
  EXPECT_EQ(failed, 0);
  EXPECT_FALSE(sub->take(50ms).has_value());
  EXPECT_EQ(sub->topic_name(), o.topic_prefix + "poses");
}

TEST(PubSub, CallbackRunsOnItsOwnThreadForEveryMessage) {
  const auto o = daf::test::isolated_options();
  Node a(o), b(o);
  auto pub = a.make_publisher<daf_msgs::BinauralAudio>("audio", "stream");
  auto sub = b.make_subscriber<daf_msgs::BinauralAudio>("audio", "stream");
  std::mutex m;
  std::vector<std::uint32_t> seen;
  sub->on_message([&](const daf_msgs::BinauralAudio& a2) {
    std::lock_guard<std::mutex> lock(m);
    seen.push_back(a2.header().seq());
  });
  ASSERT_TRUE(pub->wait_for_subscribers(1, 10s));
  daf_msgs::BinauralAudio clip;
  clip.sample_rate(44100);
  clip.channels(2);
  clip.samples().assign(2 * 44100, 0.25f);  // 353 KB: fragmented over the transports
  for (std::uint32_t i = 0; i < 20; ++i) {
    clip.header().seq(i);
    ASSERT_TRUE(pub->publish(clip));
  }
  ASSERT_TRUE(daf::runtime::wait_until([&] { std::lock_guard<std::mutex> l(m); return seen.size() == 20; }, 10s));
  for (std::uint32_t i = 0; i < 20; ++i) EXPECT_EQ(seen[i], i);
}

TEST(PubSub, LatchedStateReachesALateJoiner) {
  const auto o = daf::test::isolated_options();
  Node a(o);
  auto pub = a.make_publisher<daf_msgs::Pose2D>("state", "latched");
  ASSERT_TRUE(pub->publish(pose(1, 1.0)));
  ASSERT_TRUE(pub->publish(pose(2, 2.0)));  // only the last is kept
  Node b(o);
  auto sub = b.make_subscriber<daf_msgs::Pose2D>("state", "latched");
  auto m = sub->take(10s);
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ(m->header().seq(), 2u);
  EXPECT_FALSE(sub->take(200ms).has_value());
}

TEST(PubSub, InvalidMessagesAreDroppedAndReported) {
  const auto o = daf::test::isolated_options();
  Node a(o), b(o);
  auto pub = a.make_publisher<daf_msgs::Pose2D>("poses", "stream");
  auto sub = b.make_subscriber<daf_msgs::Pose2D>("poses", "stream");
  std::vector<std::string> reasons;
  sub->on_invalid([&](const std::string& r) { reasons.push_back(r); });
  ASSERT_TRUE(pub->wait_for_subscribers(1, 10s));
  ASSERT_TRUE(pub->publish(pose(0, std::nan(""))));
  ASSERT_TRUE(pub->publish(pose(1, 1.0)));
  auto m = sub->take(5s);
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ(m->header().seq(), 1u);
  ASSERT_EQ(reasons.size(), 1u);
  EXPECT_EQ(reasons[0], "x is not finite");
  EXPECT_EQ(sub->rejected(), 1u);
}

// Bytes no typed publisher can send: each undecodable sample is dropped and
// reported by the Subscriber that took it, and the next good one arrives.
TEST(PubSub, UndecodableSamplesAreDroppedAndReported) {
  const auto o = daf::test::isolated_options();
  Node hostile(o), a(o), b(o);
  daf::runtime::RawWriter raw(hostile, "poses", "daf_msgs::Pose2D", "stream");
  auto pub = a.make_publisher<daf_msgs::Pose2D>("poses", "stream");
  auto sub = b.make_subscriber<daf_msgs::Pose2D>("poses", "stream");
  std::vector<std::string> reasons;
  sub->on_invalid([&](const std::string& r) { reasons.push_back(r); });
  ASSERT_TRUE(raw.wait_for_readers(1, 10s));
  ASSERT_TRUE(pub->wait_for_subscribers(1, 10s));
  ASSERT_TRUE(raw.write(daf::runtime::cdr_le({1, 2, 3})));                     // truncated
  ASSERT_TRUE(raw.write({0x7f, 0x7f, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8}));       // unknown encapsulation
  std::vector<unsigned char> huge(8, 0);                                    // stamp
  for (unsigned char c : {0xff, 0xff, 0xff, 0x7f}) huge.push_back(c);       // frame_id of 2 GB
  ASSERT_TRUE(raw.write(daf::runtime::cdr_le(huge)));
  std::this_thread::sleep_for(300ms);  // the raw samples first (two writers: no order between them)
  ASSERT_TRUE(pub->publish(pose(1, 1.0)));
  auto m = sub->take(5s);
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ(m->header().seq(), 1u);
  EXPECT_DOUBLE_EQ(m->x(), 1.0);
  std::string all;
  for (const auto& r : reasons) all += r + "\n";
  EXPECT_NE(all.find("could not be decoded as daf_msgs::Pose2D"), std::string::npos) << all;
  EXPECT_EQ(sub->rejected(), 3u);
}

// The same through take() on a command topic (the simulator reads actions so).
TEST(PubSub, UndecodableSamplesAreReportedByTake) {
  const auto o = daf::test::isolated_options();
  Node hostile(o), b(o);
  daf::runtime::RawWriter raw(hostile, "action", "daf_msgs::AgentAction", "command");
  auto sub = b.make_subscriber<daf_msgs::AgentAction>("action", "command");
  std::vector<std::string> reasons;
  sub->on_invalid([&](const std::string& r) { reasons.push_back(r); });
  ASSERT_TRUE(raw.wait_for_readers(1, 10s));
  ASSERT_TRUE(raw.write(daf::runtime::cdr_le({1, 2, 3, 4, 5})));
  EXPECT_FALSE(sub->take(1s).has_value());
  ASSERT_EQ(reasons.size(), 1u);
  EXPECT_EQ(reasons[0], "a sample of 12 bytes could not be decoded as daf_msgs::AgentAction");  // padded to 4 bytes
}

// An undecodable sample and a good one waiting together: one take passes
// over the first and returns the second, which must be kept (losing it lost
// an EpisodeStart and stalled the agent in test_hostile_input).
TEST(PubSub, AGoodSampleTakenPastAnUndecodableOneIsKept) {
  const auto o = daf::test::isolated_options();
  Node hostile(o), a(o), b(o);
  daf::runtime::RawWriter raw(hostile, "poses", "daf_msgs::Pose2D", "latched");
  auto pub = a.make_publisher<daf_msgs::Pose2D>("poses", "latched");
  auto sub = b.make_subscriber<daf_msgs::Pose2D>("poses", "latched");
  std::vector<std::string> reasons;
  sub->on_invalid([&](const std::string& r) { reasons.push_back(r); });
  ASSERT_TRUE(raw.wait_for_readers(1, 10s));
  ASSERT_TRUE(pub->wait_for_subscribers(1, 10s));
  ASSERT_TRUE(raw.write(daf::runtime::cdr_le({1, 2, 3})));
  std::this_thread::sleep_for(100ms);
  ASSERT_TRUE(pub->publish(pose(4, 2.0)));
  std::this_thread::sleep_for(300ms);  // both wait in the reader
  auto m = sub->take(2s);
  ASSERT_TRUE(m.has_value()) << (reasons.empty() ? "" : reasons[0]);
  EXPECT_EQ(m->header().seq(), 4u);
  EXPECT_DOUBLE_EQ(m->x(), 2.0);
  EXPECT_EQ(reasons.size(), 1u);
}

TEST(PubSub, PrefixesAndDomainsIsolateStacks) {
  auto o = daf::test::isolated_options();
  auto other_prefix = o;
  other_prefix.topic_prefix += "other/";
  auto other_domain = o;
  other_domain.domain_id = daf::test::claim_domain(daf::test::test_seed() + 1);  // held by no other test either
  Node a(o), b(other_prefix), c(other_domain);
  auto pub = a.make_publisher<daf_msgs::Pose2D>("poses", "stream");
  auto sub_b = b.make_subscriber<daf_msgs::Pose2D>("poses", "stream");
  auto sub_c = c.make_subscriber<daf_msgs::Pose2D>("poses", "stream");
  auto abs = b.make_subscriber<daf_msgs::Pose2D>("/" + o.topic_prefix + "poses", "stream");  // absolute name
  ASSERT_TRUE(abs->wait_for_publishers(1, 10s));
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(pub->matched(), 1);
  ASSERT_TRUE(pub->publish(pose(5, 5.0)));
  EXPECT_TRUE(abs->take(5s).has_value());
  EXPECT_FALSE(sub_b->take(300ms).has_value());
  EXPECT_FALSE(sub_c->take(10ms).has_value());
}

TEST(PubSub, TopicTypeClashIsAnError) {
  const auto o = daf::test::isolated_options();
  Node a(o);
  auto p = a.make_publisher<daf_msgs::Pose2D>("x", "stream");
  EXPECT_THROW(a.make_publisher<daf_msgs::BinauralAudio>("x", "stream"), daf::runtime::DdsError);
}

TEST(NodeOptions, DomainAndTransportAreChecked) {
  setenv("DAF_DOMAIN_ID", "233", 1);
  try {
    NodeOptions::from_environment("n");
    FAIL() << "no error for domain 233";
  } catch (const daf::config::ConfigError& e) {
    EXPECT_STREQ(e.what(), "DAF_DOMAIN_ID: domain id '233' is not an integer in 0..232");
  }
  setenv("DAF_DOMAIN_ID", "12abc", 1);
  EXPECT_THROW(NodeOptions::from_environment("n"), daf::config::ConfigError);
  setenv("DAF_DOMAIN_ID", "12", 1);
  setenv("DAF_TRANSPORT", "carrier-pigeon", 1);
  EXPECT_THROW(NodeOptions::from_environment("n"), daf::config::ConfigError);
  unsetenv("DAF_TRANSPORT");
  EXPECT_EQ(NodeOptions::from_environment("n").domain_id, 12);
}

TEST(NodeOptions, UnknownQosProfileAndBadQosFileAreErrors) {
  auto o = daf::test::isolated_options();
  Node a(o);
  EXPECT_THROW(a.make_publisher<daf_msgs::Pose2D>("p", "nonexistent"), daf::config::ConfigError);
  const std::string bad = ::testing::TempDir() + "/bad_qos.xml";
  std::ofstream(bad) << "<dds><profiles><participant";
  o.qos_file = bad;
  EXPECT_THROW(Node b(o), daf::config::ConfigError);
}

}  // namespace

// A Node takes a participant id whose shared-memory port files do not exist:
// Fast DDS's lowest free id may be a killed process's, whose ports a kill -9
// can leave broken (docs/reliability.md). Two new Nodes skip the left files
// and each other's, and still talk; DAF_PARTICIPANT_ID=fastdds (the
// ablation) leaves the choice to Fast DDS.
TEST(PubSub, ANodeAvoidsThePortFilesOfTheDead) {
  auto o = daf::test::isolated_options();
  const int first = 7410 + 250 * o.domain_id;  // ids 0 and 1: unicast ports first .. first + 3
  std::vector<std::string> left;
  for (int port = first; port < first + 4; ++port) {
    left.push_back("/dev/shm/fastrtps_port" + std::to_string(port));
    std::ofstream(left.back()) << "";
  }
  {
    Node b(o), c(o);
    EXPECT_EQ(b.participant().get_qos().wire_protocol().participant_id, 2);
    EXPECT_EQ(c.participant().get_qos().wire_protocol().participant_id, 3);
    auto pub = b.make_publisher<daf_msgs::Pose2D>("poses", "latched");
    auto sub = c.make_subscriber<daf_msgs::Pose2D>("poses", "latched");
    ASSERT_TRUE(pub->wait_for_subscribers(1, 10s));
    ASSERT_TRUE(pub->publish(pose(7, 1.5)));
    const auto m = sub->take(10s);
    ASSERT_TRUE(m.has_value());
    EXPECT_EQ(m->header().seq(), 7u);
  }
  for (const auto& f : left) std::remove(f.c_str());
  // Not with the files left: Fast DDS would open them (an empty file is no
  // port: its open spins for ever).
  ::setenv("DAF_PARTICIPANT_ID", "fastdds", 1);
  {
    Node d(o);
    EXPECT_EQ(d.participant().get_qos().wire_protocol().participant_id, -1) << "the ablation chose an id itself";
  }
  ::unsetenv("DAF_PARTICIPANT_ID");
}

// Two processes that scan the port files at the same moment pick the same
// id. Here a child process, forked before any DDS thread exists, is told the
// id the parent's Node took and creates a plain Fast DDS participant on it
// (the profile the Node used): it must be created and discover the Node.
TEST(PubSub, AParticipantOfAnotherProcessOnTheSameIdFindsTheNode) {
  using namespace eprosima::fastdds::dds;
  const auto o = daf::test::isolated_options();
  int to_child[2];
  ASSERT_EQ(::pipe(to_child), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    struct Seen : DomainParticipantListener {
      eprosima::fastrtps::rtps::GuidPrefix_t wanted;
      std::atomic<bool> found{false};
      void on_participant_discovery(DomainParticipant*, eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
        if (info.status == eprosima::fastrtps::rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT && info.info.m_guid.guidPrefix == wanted)
          found = true;
      }
    } seen;
    int id = -1;
    if (::read(to_child[0], &id, sizeof id) != sizeof id || ::read(to_child[0], seen.wanted.value, 12) != 12) ::_exit(3);
    auto* factory = DomainParticipantFactory::get_instance();
    DomainParticipantQos qos;
    if (factory->load_XML_profiles_file(daf::runtime::default_qos_file()) != ReturnCode_t::RETCODE_OK ||
        factory->get_participant_qos_from_profile("daf_" + o.transport, qos) != ReturnCode_t::RETCODE_OK)
      ::_exit(4);
    qos.wire_protocol().participant_id = id;
    DomainParticipant* p = factory->create_participant(o.domain_id, qos, &seen, StatusMask::all());
    if (!p) ::_exit(1);
    for (int k = 0; k < 100 && !seen.found; ++k) std::this_thread::sleep_for(100ms);
    factory->delete_participant(p);
    ::_exit(seen.found ? 0 : 2);
  }
  ::close(to_child[0]);
  {
    Node node(o);
    const int id = node.participant().get_qos().wire_protocol().participant_id;
    EXPECT_GE(id, 0) << "the Node chose no participant id itself";
    const auto prefix = node.participant().guid().guidPrefix;
    ASSERT_EQ(::write(to_child[1], &id, sizeof id), static_cast<ssize_t>(sizeof id));
    ASSERT_EQ(::write(to_child[1], prefix.value, 12), 12);
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_NE(WEXITSTATUS(status), 1) << "Fast DDS refused a participant of another process on id " << id;
    EXPECT_NE(WEXITSTATUS(status), 2) << "the participant on the Node's id " << id << " never discovered the Node";
    EXPECT_EQ(WEXITSTATUS(status), 0);
  }
  ::close(to_child[1]);
}
