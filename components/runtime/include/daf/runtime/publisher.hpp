#pragma once
// Publisher<T>: a typed DataWriter on one topic with a named QoS profile.
#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>

#include "daf/runtime/endpoint.hpp"
#include "daf/runtime/errors.hpp"
#include "daf/runtime/messages.hpp"

namespace daf::runtime {

class Node;

// Creates a DataWriter with `profile`_writer from the QoS file.
eprosima::fastdds::dds::DataWriter* create_writer(Node& node, eprosima::fastdds::dds::Topic* topic,
                                                  const std::string& profile);
void delete_writer(Node& node, eprosima::fastdds::dds::DataWriter* writer);
// Logs a frame refused for its size (larger than the node's frame_bytes).
void log_oversized(const std::string& topic, std::size_t bytes, std::uint32_t bound);
// A volatile KEEP_ALL writer in Fast DDS 2.9 drops its oldest unacknowledged
// sample when its history is full instead of blocking. To stay lossless, the
// Publisher waits for acknowledgments before it would overflow: the window is
// the history's max_samples (0 for other QoS, where loss is the contract).
int flow_control_window(const eprosima::fastdds::dds::DataWriter& writer);

template <class T>
class Publisher : public Endpoint {
 public:
  Publisher(Node& node, const std::string& topic, const std::string& profile)
      : Endpoint(node, topic, make_type_support<T>(node_frame_bytes(node))),
        writer_(create_writer(node, topic_, profile)),
        window_(flow_control_window(*writer_)),
        bound_(kShareableFrame<T> ? node_frame_bytes(node) : 0) {}
  ~Publisher() { delete_writer(node_, writer_); }

  // False when the sample could not be queued (history full past the
  // profile's max_blocking_time) or is a frame larger than the node's bound.
  [[nodiscard]] bool publish(const T& message) {
    if (bound_ > 0) {
      if (const auto bytes = serialized_bytes(message); bytes > bound_) {
        log_oversized(topic_name_, bytes, bound_);
        return false;
      }
    }
    if (window_ > 0 && in_flight_ >= window_) {
      if (!wait_for_acknowledgments(block_timeout_)) return false;
      in_flight_ = 0;
    }
    if (!writer_->write(const_cast<T*>(&message))) return false;
    ++in_flight_;
    return true;
  }

  int matched() const {
    eprosima::fastdds::dds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return status.current_count;
  }
  bool wait_for_subscribers(int count, std::chrono::milliseconds timeout) const {
    return wait_until([&] { return matched() >= count; }, timeout);
  }
  // Blocks until every matched reader acknowledged what was written.
  bool wait_for_acknowledgments(std::chrono::milliseconds timeout) {
    const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(timeout).count();
    return writer_->wait_for_acknowledgments(
               eprosima::fastrtps::Duration_t(static_cast<int32_t>(ns / 1000000000),
                                              static_cast<uint32_t>(ns % 1000000000))) ==
           eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
  }

  eprosima::fastdds::dds::DataWriter& writer() { return *writer_; }

 private:
  eprosima::fastdds::dds::DataWriter* writer_;
  int window_;      // unacknowledged samples allowed in flight, 0 = no limit
  std::uint32_t bound_;  // serialized bytes a sample may have, 0 = any
  int in_flight_ = 0;
  std::chrono::milliseconds block_timeout_{10000};
};

}  // namespace daf::runtime
