#include "daf/runtime/component.hpp"

#include <CLI/CLI.hpp>
#include <signal.h>
#include <unistd.h>

#include <ctime>

#include "daf/config/joined.hpp"

namespace daf::runtime {

std::int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return std::int64_t{ts.tv_sec} * 1000000000 + ts.tv_nsec;
}

namespace {

// Blocks SIGINT and SIGTERM in this thread and every thread created after,
// so only signal_loop receives them (with sigwait), never a Fast DDS thread.
sigset_t block_stop_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  return set;
}

std::pair<std::string, std::string> split_setting(const std::string& text, const char* flag) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError(std::string(flag) + " '" + text + "': expected KEY=VALUE");
  return {text.substr(0, eq), text.substr(eq + 1)};
}

}  // namespace

Component::Component(std::string default_name, int argc, char** argv) : name_(std::move(default_name)) {
  block_stop_signals();
  parse_command_line(argc, argv);
  health_period_ = std::chrono::milliseconds(
      static_cast<long>(1000.0 * config_.get_or<double>("health_period", 1.0)));
  spdlog::set_pattern("%H:%M:%S.%e %^%l%$ %v");
  node_ = std::make_unique<Node>(node_options_);
  health_ = node_->make_publisher<daf_msgs::ComponentHealth>("health", "latched");
  signal_thread_ = std::thread([this] { signal_loop(); });
}

Component::~Component() {
  request_shutdown(exit_code_);
  if (heartbeat_thread_.joinable()) heartbeat_thread_.join();
  pthread_kill(signal_thread_.native_handle(), SIGTERM);  // wakes its sigwait
  signal_thread_.join();
  health_.reset();
  node_.reset();
}

void Component::parse_command_line(int argc, char** argv) {
  CLI::App app{"DAF stack component " + name_};
  std::string config_file;
  std::vector<std::string> sets, remaps, inputs, outputs;
  std::string domain, prefix, transport;
  app.add_option("--name", name_, "component name (logs, health)");
  app.add_option("--config", config_file, "YAML configuration file");
  app.add_option("--set", sets, "override a config key: KEY=VALUE (dotted keys for nesting)");
  app.add_option("--remap", remaps, "map an input or output role to a topic: ROLE=TOPIC");
  // What the launch file declares (its inputs: and outputs:), checked once the process has made its roles.
  auto* in_opt = app.add_option("--inputs", inputs, "the input roles this process must have (comma-separated)")->delimiter(',');
  auto* out_opt = app.add_option("--outputs", outputs, "the output roles this process must have (comma-separated)")->delimiter(',');
  app.add_option("--domain", domain, "DDS domain id 0..232 (default: $DAF_DOMAIN_ID or 0)");
  app.add_option("--prefix", prefix, "topic prefix (default: $DAF_TOPIC_PREFIX)");
  app.add_option("--transport", transport, "loopback | lan (default: $DAF_TRANSPORT or loopback)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    std::exit(0);
  } catch (const CLI::ParseError& e) {
    throw ConfigError(name_ + ": command line: " + e.what());
  }
  config_ = config_file.empty() ? config::Config(YAML::Node(YAML::NodeType::Map), "--set") : config::Config::load_file(config_file);
  for (const auto& s : sets) {
    const auto [key, value] = split_setting(s, "--set");
    config_.set_path(key, value);
  }
  for (const auto& r : remaps) remaps_.insert(split_setting(r, "--remap"));
  const auto roles = [](const std::vector<std::string>& v) {  // "--inputs ''" declares none
    std::set<std::string> s(v.begin(), v.end());
    s.erase("");
    return s;
  };
  if (in_opt->count() > 0) declared_inputs_ = roles(inputs);
  if (out_opt->count() > 0) declared_outputs_ = roles(outputs);
  if (!domain.empty()) setenv("DAF_DOMAIN_ID", domain.c_str(), 1);
  if (!prefix.empty()) setenv("DAF_TOPIC_PREFIX", prefix.c_str(), 1);
  if (!transport.empty()) setenv("DAF_TRANSPORT", transport.c_str(), 1);
  node_options_ = NodeOptions::from_environment(name_);
}

void Component::allow_config_keys(std::initializer_list<const char*> keys) const {
  std::vector<std::string> allowed(keys.begin(), keys.end());
  allowed.emplace_back("health_period");
  config_.require_only(allowed);
}

std::string Component::topic_for(const std::string& role) {
  roles_.insert(role);
  const auto it = remaps_.find(role);
  return it == remaps_.end() ? role : it->second;
}

void Component::check_remaps_used() const {
  for (const auto& [role, topic] : remaps_) {
    if (roles_.count(role)) continue;
    throw ConfigError(name_ + ": --remap " + role + "=" + topic + ": no input or output named '" + role +
                      "' (roles: " + config::joined(roles_) + ")");
  }
}

// The roles the launch file declares must be the ones the process made: a
// graph drawn from the file (dafctl launch --graph) is then the true one.
void Component::check_declared_roles() const {
  const auto list = [](const std::set<std::string>& s) { return "[" + config::joined(s) + "]"; };
  const auto check = [&](const char* kind, const std::optional<std::set<std::string>>& declared,
                         const std::set<std::string>& made) {
    if (!declared || *declared == made) return;
    std::string why;
    for (const auto& r : *declared)
      if (!made.count(r)) why += "; '" + r + "' is declared but the process has no such " + kind;
    for (const auto& r : made)
      if (!declared->count(r)) why += "; '" + r + "' is an " + kind + " the launch file does not declare";
    throw ConfigError(name_ + ": the launch file declares " + kind + "s " + list(*declared) + ", the process has " +
                      list(made) + why);
  };
  check("input", declared_inputs_, inputs_);
  check("output", declared_outputs_, outputs_);
}

int Component::run() {
  publish_health(daf_msgs::STARTING);
  on_start();
  try {
    check_remaps_used();
    check_declared_roles();
  } catch (...) {
    // on_start may have started threads: stop them before the error ends the process.
    request_shutdown(2);
    on_stop();
    throw;
  }
  heartbeat_thread_ = std::thread([this] { heartbeat_loop(); });
  spdlog::info("{} started on domain {}", name_, node_options_.domain_id);
  if (tick_period_.count() > 0) {
    while (!wait_for_shutdown(tick_period_)) on_tick();
  } else {
    while (!wait_for_shutdown(std::chrono::hours(1))) {
    }
  }
  on_stop();
  publish_health(daf_msgs::STOPPING);
  return exit_code_;
}

void Component::report_error(const std::string& what) {
  spdlog::error("{}", what);
  {
    // The count and the message change together: a heartbeat between them
    // would report this error's count with the previous error's message.
    std::lock_guard<std::mutex> lock(mutex_);
    ++errors_;
    last_error_ = what;
  }
  publish_health(daf_msgs::ERROR);
}

void Component::request_shutdown(int exit_code) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!shutdown_) exit_code_ = exit_code;
    shutdown_ = true;
  }
  wake_.notify_all();
}

bool Component::wait_for_shutdown(std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  return wake_.wait_for(lock, timeout, [this] { return shutdown_.load(); });
}

void Component::signal_loop() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  int sig = 0;
  while (sigwait(&set, &sig) == 0) {
    if (shutdown_) return;  // the destructor's wake-up
    spdlog::info("{}: {} received, shutting down", name_, sig == SIGINT ? "SIGINT" : "SIGTERM");
    request_shutdown(0);
    return;
  }
}

void Component::heartbeat_loop() {
  while (!wait_for_shutdown(health_period_)) publish_health(errors_ ? daf_msgs::DEGRADED : daf_msgs::OK);
}

void Component::publish_health(daf_msgs::HealthState state) {
  daf_msgs::ComponentHealth h;
  std::lock_guard<std::mutex> lock(mutex_);
  h.header().stamp_ns(monotonic_ns());
  h.header().seq(health_seq_++);
  h.name(name_);
  h.state(state);
  h.last_error(last_error_);
  h.errors(errors_);
  h.dropped_messages(dropped_);
  h.pid(static_cast<int32_t>(getpid()));
  if (!health_->publish(h)) spdlog::warn("{}: could not publish health", name_);
}

}  // namespace daf::runtime
