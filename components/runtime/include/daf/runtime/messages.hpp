#pragma once
// The generated message types and their Fast DDS type supports, bound
// together so Publisher<T> and Subscriber<T> need only T.
#include <daf_msgs/AgentActionPubSubTypes.h>
#include <daf_msgs/BinauralAudioPubSubTypes.h>
#include <daf_msgs/BlobPubSubTypes.h>
#include <daf_msgs/ComponentHealthPubSubTypes.h>
#include <daf_msgs/EpisodePubSubTypes.h>
#include <daf_msgs/HeaderPubSubTypes.h>
#include <daf_msgs/MapsPubSubTypes.h>
#include <daf_msgs/Pose2DPubSubTypes.h>
#include <daf_msgs/RgbdFramePubSubTypes.h>
#include <daf_msgs/SoundInferencePubSubTypes.h>

namespace daf::runtime {

template <class T> struct MessageTraits;  // specialised below for every message type

#define DAF_REGISTER_MESSAGE(T)                                   \
  template <> struct MessageTraits<daf_msgs::T> {                 \
    using TypeSupport = daf_msgs::T##PubSubType;                  \
    static constexpr const char* type_name = "daf_msgs::" #T;     \
  }

DAF_REGISTER_MESSAGE(Pose2D);
DAF_REGISTER_MESSAGE(BinauralAudio);
DAF_REGISTER_MESSAGE(RgbdFrame);
DAF_REGISTER_MESSAGE(OccupancyGrid);
DAF_REGISTER_MESSAGE(SemanticGrid);
DAF_REGISTER_MESSAGE(ObjectCandidates);
DAF_REGISTER_MESSAGE(LossMap);
DAF_REGISTER_MESSAGE(SoundInference);
DAF_REGISTER_MESSAGE(AgentAction);
DAF_REGISTER_MESSAGE(EpisodeStart);
DAF_REGISTER_MESSAGE(EpisodeStatus);
DAF_REGISTER_MESSAGE(ComponentHealth);
DAF_REGISTER_MESSAGE(Blob);
DAF_REGISTER_MESSAGE(PlainBlob);

#undef DAF_REGISTER_MESSAGE

}  // namespace daf::runtime
