#pragma once
// What Publisher<T> and Subscriber<T> share: the topic and its type support.
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <chrono>
#include <cstdint>
#include <string>

namespace daf::runtime {

class Node;

// The node's NodeOptions::frame_bytes (its frames' bound, 0 = unbounded).
std::uint32_t node_frame_bytes(const Node& node);

class Endpoint {
 public:
  Endpoint(Node& node, const std::string& topic, eprosima::fastdds::dds::TypeSupport type);
  ~Endpoint();
  Endpoint(const Endpoint&) = delete;
  Endpoint& operator=(const Endpoint&) = delete;

  const std::string& topic_name() const { return topic_name_; }

 protected:
  Node& node_;
  std::string topic_name_;
  eprosima::fastdds::dds::Topic* topic_ = nullptr;
};

// Polls `done` every millisecond until it holds or `timeout` passes.
template <class Pred>
bool wait_until(Pred done, std::chrono::milliseconds timeout);

}  // namespace daf::runtime

#include <thread>

template <class Pred>
bool daf::runtime::wait_until(Pred done, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}
