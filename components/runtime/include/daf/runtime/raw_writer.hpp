#pragma once
// A DataWriter that puts arbitrary bytes on a topic of the stack, under the
// type name of a real message, so tests and the conformance kit (dafctl sim
// conform) can send what no typed publisher can: truncated CDR, sequence
// lengths larger than the payload, unknown encapsulations, enum values out
// of range. Use its own Node: a participant knows one type per name.
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>

#include <chrono>
#include <cstring>
#include <functional>
#include <thread>
#include <string>
#include <vector>

#include "daf/runtime/node.hpp"
#include "daf/runtime/publisher.hpp"

namespace daf::runtime {

struct RawSample {
  std::vector<unsigned char> bytes;  // the whole payload, encapsulation included
};

class RawType : public eprosima::fastdds::dds::TopicDataType {
 public:
  explicit RawType(const std::string& type_name) {
    setName(type_name.c_str());
    m_typeSize = 1u << 22;  // room for any test payload
    m_isGetKeyDefined = false;
  }
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    const auto& s = *static_cast<RawSample*>(data);
    if (s.bytes.size() > payload->max_size) return false;
    std::memcpy(payload->data, s.bytes.data(), s.bytes.size());
    payload->length = static_cast<std::uint32_t>(s.bytes.size());
    return true;
  }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t*, void*) override { return false; }
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    return [data] { return static_cast<std::uint32_t>(static_cast<RawSample*>(data)->bytes.size()); };
  }
  void* createData() override { return new RawSample(); }
  void deleteData(void* data) override { delete static_cast<RawSample*>(data); }
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) override { return false; }
};

class RawWriter {
 public:
  RawWriter(Node& node, const std::string& topic, const std::string& type_name, const std::string& profile)
      : node_(node),
        topic_(node.acquire_topic(node.resolve(topic), eprosima::fastdds::dds::TypeSupport(new RawType(type_name)))),
        writer_(create_writer(node, topic_, profile)) {}
  ~RawWriter() {
    delete_writer(node_, writer_);
    node_.release_topic(topic_);
  }
  bool write(std::vector<unsigned char> bytes) {
    RawSample s{std::move(bytes)};
    return writer_->write(&s);
  }
  bool wait_for_readers(int count, std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    eprosima::fastdds::dds::PublicationMatchedStatus st;
    while (std::chrono::steady_clock::now() < end) {
      writer_->get_publication_matched_status(st);
      if (st.current_count >= count) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }

 private:
  Node& node_;
  eprosima::fastdds::dds::Topic* topic_;
  eprosima::fastdds::dds::DataWriter* writer_;
};

// CDR little-endian encapsulation, then `body`.
inline std::vector<unsigned char> cdr_le(std::vector<unsigned char> body) {
  std::vector<unsigned char> out{0x00, 0x01, 0x00, 0x00};
  out.insert(out.end(), body.begin(), body.end());
  return out;
}

}  // namespace daf::runtime
