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

#include <fastcdr/exceptions/Exception.h>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <cstdint>
#include <new>
#include <type_traits>

namespace daf::runtime {

// The generated type support returns false only for a payload that is too
// short; fastcdr's other errors (an unknown encapsulation, a malformed
// string, ...) escape as exceptions from the DataReader and would end the
// reading process, so a hostile publisher could kill any subscriber
// (found by tests/fuzz/fuzz_messages). This one refuses every payload it
// cannot read, and counts it on the reading thread (Fast DDS decodes in
// DataReader::take), so the Subscriber that took can report it.
struct Undecodable {
  std::uint64_t count = 0;
  std::uint32_t last_bytes = 0;
};
inline thread_local Undecodable undecodable_on_this_thread;

template <class Generated>
class SafeTypeSupport : public Generated {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    bool ok = false;
    try {
      ok = Generated::deserialize(payload, data);
    } catch (const eprosima::fastcdr::exception::Exception&) {
    } catch (const std::bad_alloc&) {
    }
    if (!ok) {
      ++undecodable_on_this_thread.count;
      undecodable_on_this_thread.last_bytes = payload->length;
    }
    return ok;
  }
};

// A type support that declares its type bounded by `max_bytes` serialized
// (encapsulation included): what Fast DDS needs to deliver it by
// data-sharing, where the writer serialises into shared memory and a reader
// on the same host deserialises from there (two copies of a frame instead of
// four: docs/performance.md). A larger sample cannot be written.
template <class Generated>
class BoundedTypeSupport : public SafeTypeSupport<Generated> {
 public:
  explicit BoundedTypeSupport(std::uint32_t max_bytes) { this->m_typeSize = max_bytes; }
  bool is_bounded() const override { return true; }
};

template <class T> struct MessageTraits;  // specialised below for every message type

#define DAF_REGISTER_MESSAGE(T)                                   \
  template <> struct MessageTraits<daf_msgs::T> {                 \
    using TypeSupport = SafeTypeSupport<daf_msgs::T##PubSubType>; \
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

// The one type that may go by data-sharing: the RGB-D frame, the stack's
// largest message (NodeOptions::frame_bytes).
template <class T>
constexpr bool kShareableFrame = std::is_same_v<T, daf_msgs::RgbdFrame>;

// Serialized size of a message, encapsulation included.
template <class T>
std::size_t serialized_bytes(const T& message) {
  return T::getCdrSerializedSize(message) + 4;
}

// The type support of T for a node whose frames are bounded by `frame_bytes`
// (0: unbounded, every message through the transport).
template <class T>
eprosima::fastdds::dds::TypeSupport make_type_support(std::uint32_t frame_bytes) {
  if constexpr (kShareableFrame<T>)
    if (frame_bytes > 0) return eprosima::fastdds::dds::TypeSupport(new BoundedTypeSupport<daf_msgs::RgbdFramePubSubType>(frame_bytes));
  return eprosima::fastdds::dds::TypeSupport(new typename MessageTraits<T>::TypeSupport());
}

}  // namespace daf::runtime
