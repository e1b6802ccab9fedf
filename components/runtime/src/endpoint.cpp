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

eprosima::fastdds::dds::DataWriter* create_writer(Node& node, eprosima::fastdds::dds::Topic* topic,
                                                  const std::string& profile) {
  eprosima::fastdds::dds::DataWriterQos qos;
  if (node.dds_publisher().get_datawriter_qos_from_profile(profile + "_writer", qos) != ReturnCode_t::RETCODE_OK)
    throw ConfigError("QoS file has no writer profile '" + profile + "' (expected " + profile + "_writer)");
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
  if (node.dds_subscriber().get_datareader_qos_from_profile(profile + "_reader", qos) != ReturnCode_t::RETCODE_OK)
    throw ConfigError("QoS file has no reader profile '" + profile + "' (expected " + profile + "_reader)");
  auto* reader = node.dds_subscriber().create_datareader(topic, qos);
  if (!reader) throw DdsError("cannot create a reader on '" + topic->get_name() + "' with profile " + profile);
  return reader;
}

void delete_reader(Node& node, eprosima::fastdds::dds::DataReader* reader) {
  node.dds_subscriber().delete_datareader(reader);
}

void log_invalid_message(const std::string& topic, const std::string& reason) {
  spdlog::warn("dropped a message on '{}': {}", topic, reason);
}

}  // namespace daf::runtime
