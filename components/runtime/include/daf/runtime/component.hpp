#pragma once
// Component: the base of every process in the stack. It parses the common
// command line (--name, --config, --set key=value, --remap role=topic,
// --domain, --prefix, --transport), owns the Node, maps input and output roles
// to topics, publishes a ComponentHealth heartbeat, and turns SIGINT/SIGTERM
// into a clean shutdown.
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "daf/config/config.hpp"
#include "daf/runtime/node.hpp"

namespace daf::runtime {

class Component {
 public:
  Component(std::string default_name, int argc, char** argv);
  virtual ~Component();
  Component(const Component&) = delete;
  Component& operator=(const Component&) = delete;

  // on_start(), then on_tick() every tick period until shutdown, then
  // on_stop(). Returns the process exit code.
  int run();

  const std::string& name() const { return name_; }
  const config::Config& config() const { return config_; }
  Node& node() { return *node_; }

  // Records an error: logged once, counted, carried by the next heartbeat.
  void report_error(const std::string& what);
  void request_shutdown(int exit_code = 0);
  bool shutdown_requested() const { return shutdown_; }
  // Sleeps until shutdown or `timeout`; true when shutdown was requested.
  bool wait_for_shutdown(std::chrono::milliseconds timeout);

 protected:
  virtual void on_start() {}
  virtual void on_tick() {}
  virtual void on_stop() {}
  void set_tick_period(std::chrono::milliseconds period) { tick_period_ = period; }
  // Rejects config keys other than `keys` and the keys every component has
  // (health_period), so a mistyped key is an error naming it.
  void allow_config_keys(std::initializer_list<const char*> keys) const;

  // Topic of a role: its --remap, else the role name itself.
  std::string topic_for(const std::string& role);

  template <class T>
  std::unique_ptr<Publisher<T>> output(const std::string& role, const std::string& profile) {
    outputs_.insert(role);
    return node_->make_publisher<T>(topic_for(role), profile);
  }
  // An input whose bad messages are reported as component errors.
  template <class T>
  std::unique_ptr<Subscriber<T>> input(const std::string& role, const std::string& profile) {
    inputs_.insert(role);
    auto sub = node_->make_subscriber<T>(topic_for(role), profile);
    sub->on_invalid([this, topic = sub->topic_name()](const std::string& why) {
      ++dropped_;
      report_error("dropped a message on '" + topic + "': " + why);
    });
    return sub;
  }

 private:
  void parse_command_line(int argc, char** argv);
  void heartbeat_loop();
  void signal_loop();
  void publish_health(daf_msgs::HealthState state);
  void check_remaps_used() const;
  void check_declared_roles() const;

  std::string name_;
  config::Config config_;
  std::map<std::string, std::string> remaps_;
  std::set<std::string> roles_;
  std::set<std::string> inputs_, outputs_;                    // the roles on_start created
  std::optional<std::set<std::string>> declared_inputs_, declared_outputs_;  // --inputs / --outputs
  NodeOptions node_options_;
  std::unique_ptr<Node> node_;
  std::unique_ptr<Publisher<daf_msgs::ComponentHealth>> health_;
  std::chrono::milliseconds tick_period_{0};
  std::chrono::milliseconds health_period_{1000};

  std::atomic<bool> shutdown_{false};
  std::atomic<int> exit_code_{0};
  std::mutex mutex_;
  std::condition_variable wake_;
  std::string last_error_;
  std::atomic<std::uint64_t> errors_{0};
  std::atomic<std::uint64_t> dropped_{0};
  std::uint32_t health_seq_ = 0;
  std::thread signal_thread_;
  std::thread heartbeat_thread_;
};

// Runs component C as a process: its exit code, 2 for a configuration error.
template <class C>
int run_component(int argc, char** argv) {
  try {
    C component(argc, argv);
    return component.run();
  } catch (const ConfigError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}

// Nanoseconds of CLOCK_MONOTONIC, the stamp clock of message headers.
std::int64_t monotonic_ns();

}  // namespace daf::runtime
