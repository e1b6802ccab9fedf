#pragma once
// Subscriber<T>: a typed DataReader on one topic with a named QoS profile.
// Two ways to read: take(timeout) blocks the caller, or on_message(callback)
// runs the callback on a thread of this subscriber (never on Fast DDS's one
// listener thread, so a slow callback cannot stall other readers).
// Every sample is checked by validate_message(); a bad one is dropped and
// reported to the invalid-message handler, never handed on.
#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <thread>

#include "daf/runtime/endpoint.hpp"
#include "daf/runtime/message_validation.hpp"
#include "daf/runtime/messages.hpp"

namespace daf::runtime {

class Node;

eprosima::fastdds::dds::DataReader* create_reader(Node& node, eprosima::fastdds::dds::Topic* topic,
                                                  const std::string& profile);
void delete_reader(Node& node, eprosima::fastdds::dds::DataReader* reader);
// Logs a dropped message (the default invalid-message handler).
void log_invalid_message(const std::string& topic, const std::string& reason);

template <class T>
class Subscriber : public Endpoint {
 public:
  using Callback = std::function<void(const T&)>;
  using InvalidHandler = std::function<void(const std::string& reason)>;

  Subscriber(Node& node, const std::string& topic, const std::string& profile)
      : Endpoint(node, topic, make_type_support<T>(node_frame_bytes(node))),
        reader_(create_reader(node, topic_, profile)),
        sample_(std::make_unique<T>()) {
    invalid_ = [name = topic_name_](const std::string& why) { log_invalid_message(name, why); };
  }
  ~Subscriber() {
    stop_dispatch();
    delete_reader(node_, reader_);
  }

  // Next valid message, or nothing after `timeout`.
  std::optional<T> take(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      if (take_valid()) return std::optional<T>(std::move(*sample_));
      const auto left = deadline - std::chrono::steady_clock::now();
      if (left <= std::chrono::nanoseconds(0)) return std::nullopt;
      const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(left).count();
      reader_->wait_for_unread_message(eprosima::fastrtps::Duration_t(
          static_cast<int32_t>(ns / 1000000000), static_cast<uint32_t>(ns % 1000000000)));
    }
  }

  // Runs `callback` for every valid message on this subscriber's own thread;
  // an empty callback stops the thread.
  void on_message(Callback callback) {
    stop_dispatch();
    callback_ = std::move(callback);
    if (!callback_) return;
    running_ = true;
    dispatcher_ = std::thread([this] { dispatch_loop(); });
  }

  void on_invalid(InvalidHandler handler) { invalid_ = std::move(handler); }

  int matched() const {
    eprosima::fastdds::dds::SubscriptionMatchedStatus status;
    reader_->get_subscription_matched_status(status);
    return status.current_count;
  }
  bool wait_for_publishers(int count, std::chrono::milliseconds timeout) const {
    return wait_until([&] { return matched() >= count; }, timeout);
  }
  std::uint64_t rejected() const { return rejected_; }
  eprosima::fastdds::dds::DataReader& reader() { return *reader_; }

 private:
  // Takes samples until one is valid data that passes validation.
  // A sample the type support could not decode is reported too.
  bool take_valid() {
    eprosima::fastdds::dds::SampleInfo info;
    for (;;) {
      const auto undecodable = undecodable_on_this_thread.count;
      const auto rc = reader_->take_next_sample(sample_.get(), &info);
      // Fast DDS 2.9 passes over the samples it cannot decode within one
      // take and returns the next good one, if any, decoded in full.
      const auto failed = undecodable_on_this_thread.count - undecodable;
      if (failed > 0) {
        rejected_ += failed;
        const std::string bytes = std::to_string(undecodable_on_this_thread.last_bytes) + " bytes";
        invalid_((failed == 1 ? "a sample of " + bytes : std::to_string(failed) + " samples (the last of " + bytes + ")") +
                 " could not be decoded as " + MessageTraits<T>::type_name);
      }
      if (rc != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) break;
      if (!info.valid_data) continue;
      const std::string reason = validate_message(*sample_);
      if (reason.empty()) return true;
      ++rejected_;
      invalid_(reason);
    }
    return false;
  }

  // Waits on the reader itself (no WaitSet: one wake-up less per message);
  // the bounded wait lets stop_dispatch() end the loop within 50 ms.
  void dispatch_loop() {
    while (running_) {
      while (running_ && take_valid()) callback_(*sample_);
      if (running_) reader_->wait_for_unread_message(eprosima::fastrtps::Duration_t(0, 50000000));
    }
  }

  void stop_dispatch() {
    if (!dispatcher_.joinable()) return;
    running_ = false;
    dispatcher_.join();
  }

  eprosima::fastdds::dds::DataReader* reader_;
  std::unique_ptr<T> sample_;  // on the heap: some messages are megabytes
  Callback callback_;
  InvalidHandler invalid_;
  std::atomic<bool> running_{false};
  std::atomic<std::uint64_t> rejected_{0};
  std::thread dispatcher_;
};

}  // namespace daf::runtime
