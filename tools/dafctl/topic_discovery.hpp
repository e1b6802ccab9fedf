#pragma once
// The topics a domain's remote endpoints announce: names, types, writer
// and reader counts and the writers' QoS (for dafctl topic, record).
#include <fastdds/dds/domain/DomainParticipantListener.hpp>

#include <chrono>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <utility>

namespace daf::dafctl {

struct TopicInfo {
  std::string type;
  int writers = 0;
  int readers = 0;
  bool latched = false;   // a transient-local writer
  bool reliable = false;
};

// Collects the topics announced by remote endpoints.
class TopicDiscovery : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  using DomainParticipant = eprosima::fastdds::dds::DomainParticipant;
  using ReaderDiscoveryInfo = eprosima::fastrtps::rtps::ReaderDiscoveryInfo;
  using WriterDiscoveryInfo = eprosima::fastrtps::rtps::WriterDiscoveryInfo;
  void on_publisher_discovery(DomainParticipant*, WriterDiscoveryInfo&& info) override {
    const int delta = info.status == WriterDiscoveryInfo::DISCOVERED_WRITER ? 1
                      : info.status == WriterDiscoveryInfo::REMOVED_WRITER ? -1
                                                                                                                    : 0;
    std::lock_guard<std::mutex> lock(mutex_);
    auto& t = topics_[info.info.topicName().to_string()];
    t.type = info.info.typeName().to_string();
    t.writers += delta;
    if (delta > 0) {
      t.latched = info.info.m_qos.m_durability.kind == eprosima::fastdds::dds::TRANSIENT_LOCAL_DURABILITY_QOS;
      t.reliable = info.info.m_qos.m_reliability.kind == eprosima::fastdds::dds::RELIABLE_RELIABILITY_QOS;
    }
  }
  void on_subscriber_discovery(DomainParticipant*, ReaderDiscoveryInfo&& info) override {
    const int delta = info.status == ReaderDiscoveryInfo::DISCOVERED_READER ? 1
                      : info.status == ReaderDiscoveryInfo::REMOVED_READER ? -1
                                                                                                                    : 0;
    std::lock_guard<std::mutex> lock(mutex_);
    auto& t = topics_[info.info.topicName().to_string()];
    t.type = info.info.typeName().to_string();
    t.readers += delta;
  }
  std::map<std::string, TopicInfo> topics() {
    std::lock_guard<std::mutex> lock(mutex_);
    return topics_;
  }
  // Waits until some writer announces `topic` (timeout 0: for ever), or `stop` says so.
  bool wait_for_writer(const std::string& topic, TopicInfo& found, double timeout_s, const std::function<bool()>& stop) {
    using namespace std::chrono;
    const auto deadline = steady_clock::now() + duration<double>(timeout_s > 0 ? timeout_s : 1e9);
    while (!stop() && steady_clock::now() < deadline) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        auto it = topics_.find(topic);
        if (it != topics_.end() && it->second.writers > 0) {
          found = it->second;
          return true;
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }

 private:
  std::mutex mutex_;
  std::map<std::string, TopicInfo> topics_;
};

// The profile a tool reads a discovered writer with, and the one a player
// offers again: latched writers keep their last sample for late readers
// (read with history, reliably); best-effort writers are sensors; the rest
// are streams.
inline std::pair<std::string, std::string> profiles_for(const TopicInfo& t) {
  if (t.latched) return {"record", "latched"};
  if (!t.reliable) return {"sensor", "sensor"};
  return {"stream", "stream"};
}

}  // namespace daf::dafctl
