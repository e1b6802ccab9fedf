#pragma once
// Every message type the stack reads, for the message fuzzer and its seeds:
// a call of f(T{}) for each, in a fixed order (the fuzzer's first byte picks one).
#include "daf/runtime/messages.hpp"

namespace daf::fuzz {

constexpr int kMessageTypes = 14;

template <class F>
void with_message_type(int index, F&& f) {
  switch (index % kMessageTypes) {
    case 0: return f(daf_msgs::Pose2D{});
    case 1: return f(daf_msgs::BinauralAudio{});
    case 2: return f(daf_msgs::RgbdFrame{});
    case 3: return f(daf_msgs::OccupancyGrid{});
    case 4: return f(daf_msgs::SemanticGrid{});
    case 5: return f(daf_msgs::ObjectCandidates{});
    case 6: return f(daf_msgs::LossMap{});
    case 7: return f(daf_msgs::SoundInference{});
    case 8: return f(daf_msgs::AgentAction{});
    case 9: return f(daf_msgs::EpisodeStart{});
    case 10: return f(daf_msgs::EpisodeStatus{});
    case 11: return f(daf_msgs::ComponentHealth{});
    case 12: return f(daf_msgs::Blob{});
    default: return f(daf_msgs::PlainBlob{});
  }
}

}  // namespace daf::fuzz
