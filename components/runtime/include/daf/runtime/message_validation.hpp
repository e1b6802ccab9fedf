#pragma once
// Checks that a message from the wire is internally consistent before any
// component trusts it: sizes agree with buffers, numbers are finite, enums
// are in range. Each returns "" when the message is valid, otherwise one
// line saying what is wrong.
#include <string>

#include "daf/runtime/messages.hpp"

namespace daf::runtime {

// Limits that keep a hostile sender from making a reader allocate without bound.
constexpr unsigned kMaxImageSide = 4096;
constexpr unsigned kMaxGridSide = 4096;
constexpr unsigned kMaxAudioChannels = 16;
constexpr unsigned kMaxSampleRate = 384000;

std::string validate_message(const daf_msgs::MessageHeader& m);
std::string validate_message(const daf_msgs::GridInfo& m);
std::string validate_message(const daf_msgs::Pose2D& m);
std::string validate_message(const daf_msgs::BinauralAudio& m);
std::string validate_message(const daf_msgs::RgbdFrame& m);
std::string validate_message(const daf_msgs::OccupancyGrid& m);
std::string validate_message(const daf_msgs::SemanticGrid& m);
std::string validate_message(const daf_msgs::ObjectCandidates& m);
std::string validate_message(const daf_msgs::LossMap& m);
std::string validate_message(const daf_msgs::SoundInference& m);
std::string validate_message(const daf_msgs::AgentAction& m);
std::string validate_message(const daf_msgs::EpisodeStart& m);
std::string validate_message(const daf_msgs::EpisodeStatus& m);
std::string validate_message(const daf_msgs::ComponentHealth& m);
std::string validate_message(const daf_msgs::Blob& m);
std::string validate_message(const daf_msgs::PlainBlob& m);

}  // namespace daf::runtime
