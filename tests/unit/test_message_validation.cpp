#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "daf/runtime/message_json.hpp"
#include "daf/runtime/message_validation.hpp"
#include "daf/runtime/messages.hpp"

namespace {

using daf::runtime::validate_message;

daf_msgs::RgbdFrame frame(unsigned w, unsigned h) {
  daf_msgs::RgbdFrame f;
  f.width(w);
  f.height(h);
  f.intrinsics().fx(100);
  f.intrinsics().fy(100);
  f.camera_pose().qw(1);
  f.rgb().resize(3 * w * h);
  f.depth().assign(w * h, 1.5f);
  return f;
}

TEST(Validation, RgbdFrameSizesMustAgreeWithBuffers) {
  auto f = frame(4, 3);
  EXPECT_EQ(validate_message(f), "");
  f.depth().pop_back();
  EXPECT_EQ(validate_message(f), "depth has 11 elements, expected 12");
  f = frame(4, 3);
  f.rgb().resize(5);
  EXPECT_EQ(validate_message(f), "rgb has 5 elements, expected 36");
  f = frame(4, 3);
  f.category().resize(2);
  EXPECT_EQ(validate_message(f), "category has 2 elements, expected 12");
  f = frame(4, 3);
  f.depth()[3] = -1.0f;
  EXPECT_EQ(validate_message(f), "depth contains NaN, infinite or negative values");
  f.depth()[3] = std::nanf("");
  EXPECT_EQ(validate_message(f), "depth contains NaN, infinite or negative values");
  f = frame(0, 3);
  EXPECT_EQ(validate_message(f), "image size 0 x 3 is out of range");
  f = frame(4, 3);
  f.camera_pose().qw(2);
  EXPECT_EQ(validate_message(f), "camera_pose quaternion is not unit length");
}

TEST(Validation, AudioChannelsAndSamples) {
  daf_msgs::BinauralAudio a;
  a.sample_rate(44100);
  a.channels(2);
  a.samples().assign(10, 0.1f);
  EXPECT_EQ(validate_message(a), "");
  a.samples().push_back(0.f);
  EXPECT_EQ(validate_message(a), "samples has 11 values, not a multiple of 2 channels");
  a.samples().pop_back();
  a.samples()[0] = INFINITY;
  EXPECT_EQ(validate_message(a), "samples contain NaN or infinity");
  a.channels(0);
  EXPECT_EQ(validate_message(a), "channels 0 is out of range (1..16)");
  a.channels(2);
  a.sample_rate(0);
  EXPECT_EQ(validate_message(a), "sample_rate 0 is out of range (1..384000)");
  a.sample_rate(44100);
  a.samples()[0] = 0.1f;
  a.listener_yaw(NAN);  // not valid: not looked at
  EXPECT_EQ(validate_message(a), "");
  a.listener_valid(true);
  EXPECT_EQ(validate_message(a), "the listener pose is not finite");
  a.listener_yaw(1.5);
  EXPECT_EQ(validate_message(a), "");
}

TEST(Validation, GridsAndEnums) {
  daf_msgs::OccupancyGrid g;
  g.info().resolution(0.1);
  g.info().width(3);
  g.info().height(2);
  g.cells().assign(6, 255);
  g.confidence().assign(6, 0.f);
  EXPECT_EQ(validate_message(g), "");
  g.cells()[2] = 7;
  EXPECT_EQ(validate_message(g), "cells hold a value other than 0, 100 or 255");
  g.cells().resize(5);
  EXPECT_EQ(validate_message(g), "cells has 5 elements, expected 6");
  g.info().resolution(-1);
  EXPECT_EQ(validate_message(g), "info.resolution must be a positive number");
  g.info().resolution(0.1);
  g.info().width(100000);
  EXPECT_EQ(validate_message(g), "info grid 100000 x 2 exceeds 4096");

  daf_msgs::AgentAction act;
  act.action(daf_msgs::FOUND);
  EXPECT_EQ(validate_message(act), "");
  act.action(static_cast<daf_msgs::ActionType>(9));
  EXPECT_EQ(validate_message(act), "action 9 is not a known action");

  daf_msgs::SoundInference s;
  EXPECT_EQ(validate_message(s), "");
  s.category_prob()[3] = 1.5f;
  EXPECT_EQ(validate_message(s), "category_prob holds a value outside [0, 1]");
  s.category_prob()[3] = 0.5f;
  s.latent_mean().resize(8);
  EXPECT_EQ(validate_message(s), "latent_std has 0 elements, expected 8");
}

TEST(MessageJson, SummarisesLongArraysAndNamesEnums) {
  auto f = frame(4, 3);
  f.header().seq(7);
  const auto j = daf::runtime::to_json(f);
  EXPECT_EQ(j["header"]["seq"], 7);
  EXPECT_EQ(j["depth"]["size"], 12);
  EXPECT_EQ(j["depth"]["head"].size(), 8u);
  EXPECT_FLOAT_EQ(j["depth"]["max"].get<float>(), 1.5f);
  const auto full = daf::runtime::to_json(f, {true, 8});
  EXPECT_EQ(full["depth"].size(), 12u);
  daf_msgs::AgentAction a;
  a.action(daf_msgs::TURN_LEFT);
  a.step(3);
  EXPECT_EQ(daf::runtime::to_json(a)["action"], "turn_left");
  const auto yaml = daf::runtime::to_yaml(daf::runtime::to_json(a));
  EXPECT_NE(yaml.find("action: turn_left"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("step: 3"), std::string::npos) << yaml;
}

TEST(Validation, LossMapBeliefMustBeADistributionOnTheGrid) {
  daf_msgs::LossMap m;
  m.info().resolution(0.1);
  m.info().width(2);
  m.info().height(2);
  m.values({0.1f, 0.2f, 0.3f, 0.4f});
  EXPECT_EQ(validate_message(m), "");  // no belief: the loss map alone
  m.probability({0.25f, 0.25f, 0.25f, 0.25f});
  EXPECT_EQ(validate_message(m), "");
  m.probability({0.25f, 0.25f, 0.25f});
  EXPECT_EQ(validate_message(m), "probability has 3 elements, expected 4");
  m.probability({0.5f, 0.5f, 0.5f, 0.5f});
  EXPECT_EQ(validate_message(m), "probability sums to 2.000000, not 1");
  m.probability({0.5f, std::nanf(""), 0.25f, 0.25f});
  EXPECT_EQ(validate_message(m), "probability holds a negative or non-finite value");
  m.probability({0.25f, 0.25f, 0.25f, 0.25f});
  m.belief_x(INFINITY);
  EXPECT_EQ(validate_message(m), "belief_x is not finite");
}

}  // namespace

// A payload with an encapsulation fastcdr does not know: the generated type
// support lets BadParamException escape (it would end a reading process);
// the runtime's refuses the payload. Found by tests/fuzz/fuzz_messages.
TEST(TypeSupport, AnUnreadablePayloadIsRefusedNotThrown) {
  eprosima::fastrtps::rtps::SerializedPayload_t payload(64);
  const unsigned char bytes[16] = {0x00, 0x09, 0x00, 0x00};  // encapsulation kind 9: no such thing
  std::memcpy(payload.data, bytes, sizeof bytes);
  payload.length = sizeof bytes;
  daf_msgs::Pose2D pose;
  daf_msgs::Pose2DPubSubType generated;
  EXPECT_THROW(generated.deserialize(&payload, &pose), eprosima::fastcdr::exception::Exception);
  daf::runtime::MessageTraits<daf_msgs::Pose2D>::TypeSupport safe;
  EXPECT_FALSE(safe.deserialize(&payload, &pose));
  // A payload cut short is refused by both.
  payload.length = 6;
  payload.data[1] = 0x01;  // CDR little-endian
  EXPECT_FALSE(safe.deserialize(&payload, &pose));
}
