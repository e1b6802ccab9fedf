#pragma once
// A Node owns one DomainParticipant and creates typed publishers and
// subscribers on it. Everything DDS-specific in the stack goes through here.
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "daf/runtime/dds_names.hpp"

namespace daf::runtime {

template <class T> class Publisher;
template <class T> class Subscriber;

struct NodeOptions {
  std::string name = "daf";
  int domain_id = 0;
  std::string topic_prefix;        // prepended to every relative topic name
  // loopback | udp (loopback UDP, no shared memory) | lan (UDP on every
  // interface + shared memory) | lan_udp (UDP on every interface only)
  std::string transport = "loopback";
  std::string qos_file;            // empty: default_qos_file()
  std::string security_dir;        // DDS-Security files (security.hpp); empty: none
  std::string security_identity;   // whose identity in security_dir; empty: name
  // The largest RGB-D frame, serialized, this node writes or reads by Fast
  // DDS data-sharing (the "frames" profile, same host, loopback and lan
  // transports): a writer keeps a pool of such slots in /dev/shm (two for
  // the latched frames: 2 MiB for the stack's 1 MiB). 0: frames
  // go through the transport like every other message. Writer and reader
  // must agree (dafctl launch gives every component the file's frame_bytes).
  std::uint32_t frame_bytes = 0;

  // Defaults overridden by DAF_DOMAIN_ID, DAF_TOPIC_PREFIX, DAF_TRANSPORT,
  // DAF_QOS_FILE, DAF_SECURITY_DIR, DAF_SECURITY_IDENTITY and
  // DAF_FRAME_BYTES; a bad value is a ConfigError naming the variable.
  static NodeOptions from_environment(const std::string& name);
  void validate() const;
};

// DAF_QOS_FILE if set, else config/qos/daf_qos.xml of the source tree.
std::string default_qos_file();

// Loads a QoS profile file once per process (Fast DDS keeps profiles globally).
void load_qos_file(const std::string& file);

class Node {
 public:
  // `listener` (optional, not owned) sees discovery events, for tools.
  explicit Node(NodeOptions options, eprosima::fastdds::dds::DomainParticipantListener* listener = nullptr);
  ~Node();
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  // profile: stream | latched | command | sensor (config/qos/daf_qos.xml), or
  // frames: latched by data-sharing where frame_bytes allows (endpoint.cpp).
  template <class T>
  std::unique_ptr<Publisher<T>> make_publisher(const std::string& topic, const std::string& profile);
  template <class T>
  std::unique_ptr<Subscriber<T>> make_subscriber(const std::string& topic, const std::string& profile);

  // "frames" -> prefix + "frames"; a leading '/' makes a name absolute (no prefix).
  std::string resolve(const std::string& topic) const;

  const NodeOptions& options() const { return options_; }
  eprosima::fastdds::dds::DomainParticipant& participant() { return *participant_; }
  eprosima::fastdds::dds::Publisher& dds_publisher() { return *publisher_; }
  eprosima::fastdds::dds::Subscriber& dds_subscriber() { return *subscriber_; }

  // Topics are shared by the endpoints of one participant; counted so the last
  // endpoint deletes it.
  eprosima::fastdds::dds::Topic* acquire_topic(const std::string& resolved_name,
                                               eprosima::fastdds::dds::TypeSupport type);
  void release_topic(eprosima::fastdds::dds::Topic* topic);

 private:
  NodeOptions options_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::mutex topics_mutex_;
  std::map<std::string, std::pair<eprosima::fastdds::dds::Topic*, int>> topics_;
};

}  // namespace daf::runtime

#include "daf/runtime/publisher.hpp"
#include "daf/runtime/subscriber.hpp"

namespace daf::runtime {

template <class T>
std::unique_ptr<Publisher<T>> Node::make_publisher(const std::string& topic, const std::string& profile) {
  return std::make_unique<Publisher<T>>(*this, topic, profile);
}

template <class T>
std::unique_ptr<Subscriber<T>> Node::make_subscriber(const std::string& topic, const std::string& profile) {
  return std::make_unique<Subscriber<T>>(*this, topic, profile);
}

}  // namespace daf::runtime
