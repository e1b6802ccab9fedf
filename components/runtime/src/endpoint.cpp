#include "daf/runtime/endpoint.hpp"

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <spdlog/spdlog.h>

#include "daf/runtime/node.hpp"

#include <algorithm>

namespace daf::runtime {

using eprosima::fastrtps::types::ReturnCode_t;

Endpoint::Endpoint(Node& node, const std::string& topic, eprosima::fastdds::dds::TypeSupport type)
    : node_(node), topic_name_(node.resolve(topic)), topic_(node.acquire_topic(topic_name_, type)) {}

Endpoint::~Endpoint() { node_.release_topic(topic_); }

std::uint32_t node_frame_bytes(const Node& node) { return node.options().frame_bytes; }

namespace {

// "frames" is the latched profile (a step's frame is state a late joiner
// needs) with data-sharing: Fast DDS uses it between a writer and a reader
// of one host when both have it and the type is bounded (a node with
// frame_bytes), and the transport for any other reader. Every other profile
// stays off data-sharing: a volatile data-sharing reader misses what was
// written between the writer's match and its own (measured: 4 and 6 first
// samples of 15 lost in two runs), which the transport's reliable repair does not.
std::string qos_profile_of(const std::string& profile) { return profile == "frames" ? "latched" : profile; }

eprosima::fastdds::dds::DataSharingQosPolicy data_sharing(const Node& node, const std::string& profile) {
  eprosima::fastdds::dds::DataSharingQosPolicy policy;
  if (profile == "frames" && node.options().frame_bytes > 0 && has_shared_memory(node.options().transport))
    policy.automatic();
  else
    policy.off();
  return policy;
}

}  // namespace

eprosima::fastdds::dds::DataWriter* create_writer(Node& node, eprosima::fastdds::dds::Topic* topic,
                                                  const std::string& profile) {
  eprosima::fastdds::dds::DataWriterQos qos;
  if (node.dds_publisher().get_datawriter_qos_from_profile(qos_profile_of(profile) + "_writer", qos) != ReturnCode_t::RETCODE_OK)
    throw ConfigError("QoS file has no writer profile '" + profile + "' (expected " + qos_profile_of(profile) + "_writer)");
  qos.data_sharing() = data_sharing(node, profile);
  auto* writer = node.dds_publisher().create_datawriter(topic, qos);
  if (!writer) throw DdsError("cannot create a writer on '" + topic->get_name() + "' with profile " + profile);
  return writer;
}

void delete_writer(Node& node, eprosima::fastdds::dds::DataWriter* writer) {
  node.dds_publisher().delete_datawriter(writer);
}

int flow_control_window(const eprosima::fastdds::dds::DataWriter& writer) {
  const auto qos = writer.get_qos();
  const bool lossless = qos.reliability().kind == eprosima::fastdds::dds::RELIABLE_RELIABILITY_QOS &&
                        qos.history().kind == eprosima::fastdds::dds::KEEP_ALL_HISTORY_QOS &&
                        qos.durability().kind == eprosima::fastdds::dds::VOLATILE_DURABILITY_QOS;
  return lossless ? std::max(1, qos.resource_limits().max_samples) : 0;
}

eprosima::fastdds::dds::DataReader* create_reader(Node& node, eprosima::fastdds::dds::Topic* topic,
                                                  const std::string& profile) {
  eprosima::fastdds::dds::DataReaderQos qos;
  if (node.dds_subscriber().get_datareader_qos_from_profile(qos_profile_of(profile) + "_reader", qos) != ReturnCode_t::RETCODE_OK)
    throw ConfigError("QoS file has no reader profile '" + profile + "' (expected " + qos_profile_of(profile) + "_reader)");
  qos.data_sharing() = data_sharing(node, profile);
  auto* reader = node.dds_subscriber().create_datareader(topic, qos);
  if (!reader) throw DdsError("cannot create a reader on '" + topic->get_name() + "' with profile " + profile);
  return reader;
}

void delete_reader(Node& node, eprosima::fastdds::dds::DataReader* reader) {
  node.dds_subscriber().delete_datareader(reader);
}

void log_oversized(const std::string& topic, std::size_t bytes, std::uint32_t bound) {
  spdlog::error("not sent on '{}': a frame of {} bytes serialized is larger than this node's frame_bytes ({}, "
                "DAF_FRAME_BYTES or the launch file's frame_bytes)",
                topic, bytes, bound);
}

void log_invalid_message(const std::string& topic, const std::string& reason) {
  spdlog::warn("dropped a message on '{}': {}", topic, reason);
}

}  // namespace daf::runtime
