#include "conform_commands.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <thread>

#include "command_family.hpp"
#include "daf/runtime/errors.hpp"
#include "daf/runtime/messages.hpp"
#include "daf/runtime/node.hpp"
#include "daf/runtime/raw_writer.hpp"
#include "launch_file.hpp"

namespace daf::dafctl {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using config::ConfigError;

// A child in a process group of its own, so that an agent that is a stack of
// processes (dafctl launch) freezes, stops or dies as one.
// The processes whose parent is `parent` (field 4 of /proc/PID/stat).
std::vector<pid_t> children_of(pid_t parent) {
  std::vector<pid_t> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/proc", ec)) {
    const auto name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(e.path() / "stat");
    std::string line;
    if (!std::getline(stat, line)) continue;
    const auto close = line.rfind(')');  // the command name may hold spaces
    if (close == std::string::npos) continue;
    std::istringstream rest(line.substr(close + 2));
    char state = 0;
    pid_t ppid = 0;
    if (rest >> state >> ppid && ppid == parent) out.push_back(std::stoi(name));
  }
  return out;
}

class Child {
 public:
  Child(const std::vector<std::string>& argv, const fs::path& log) {
    pid_ = ::fork();
    if (pid_ < 0) throw ConfigError("cannot fork for " + argv.front());
    if (pid_ == 0) {
      ::setpgid(0, 0);
      sigset_t none;
      sigemptyset(&none);
      ::sigprocmask(SIG_SETMASK, &none, nullptr);
      const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
      if (fd >= 0) {
        ::dup2(fd, STDOUT_FILENO);
        ::dup2(fd, STDERR_FILENO);
      }
      std::vector<char*> args;
      for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      ::execvp(args[0], args.data());
      std::perror(args[0]);
      ::_exit(127);
    }
    ::setpgid(pid_, pid_);  // also here: no race with the child's own call
  }
  ~Child() { stop(); }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  void signal(int sig) const {
    if (!reaped_) ::kill(-pid_, sig);
  }
  // `sig` to the child and every process it started, parents first: a
  // launcher puts its children in process groups of their own.
  void signal_tree(int sig) const {
    if (reaped_) return;
    std::vector<pid_t> tree{pid_};
    for (std::size_t i = 0; i < tree.size(); ++i)
      for (const pid_t c : children_of(tree[i])) tree.push_back(c);
    for (const pid_t p : tree) ::kill(p, sig);
  }
  // Whether it has exited, waiting up to `wait`.
  bool exited(std::chrono::milliseconds wait) {
    const auto end = Clock::now() + wait;
    while (!reaped_) {
      if (::waitpid(pid_, &status_, WNOHANG) == pid_) reaped_ = true;
      else if (Clock::now() >= end) return false;
      else std::this_thread::sleep_for(20ms);
    }
    return true;
  }
  std::string exit_text() const {
    if (!reaped_) return "still running";
    if (WIFEXITED(status_)) return "exit " + std::to_string(WEXITSTATUS(status_));
    return "killed by signal " + std::to_string(WTERMSIG(status_));
  }
  bool exited_zero() const { return reaped_ && WIFEXITED(status_) && WEXITSTATUS(status_) == 0; }
  // SIGTERM to the group (after SIGCONT, were it frozen), SIGKILL to the tree after 5 s.
  void stop() {
    if (reaped_) return;
    signal_tree(SIGCONT);  // were it frozen
    signal(SIGTERM);
    if (!exited(5000ms)) {
      signal_tree(SIGKILL);
      exited(5000ms);
    }
    ::kill(-pid_, SIGKILL);  // what is left of the group
  }

 private:
  pid_t pid_ = -1;
  int status_ = 0;
  bool reaped_ = false;
};

struct Clause {
  std::string name;
  bool passed;
  std::string detail;
};

// What the kit sees of the simulator: the current step, the statuses, the health errors.
class Observer {
 public:
  explicit Observer(runtime::Node& node)
      : pose_(node.make_subscriber<daf_msgs::Pose2D>("pose", "latched")),
        status_(node.make_subscriber<daf_msgs::EpisodeStatus>("episode_status", "command")),
        health_(node.make_subscriber<daf_msgs::ComponentHealth>("health", "command")) {
    pose_->on_message([this](const daf_msgs::Pose2D& p) {
      std::lock_guard<std::mutex> lock(mutex_);
      auto& step = steps_[p.header().episode_id()];
      step = std::max(step, static_cast<int>(p.header().seq()));
      last_pose_ = Clock::now();
      changed_.notify_all();
    });
    status_->on_message([this](const daf_msgs::EpisodeStatus& s) {
      std::lock_guard<std::mutex> lock(mutex_);
      statuses_[s.header().episode_id()] = s;
      changed_.notify_all();
    });
    health_->on_message([this](const daf_msgs::ComponentHealth& h) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (h.name() == "sim_bridge" && h.state() == daf_msgs::ERROR) errors_.push_back(h.last_error());
    });
  }
  // Whether the simulator's pose, status and health writers matched these readers.
  bool wait_matched(std::chrono::milliseconds timeout) const {
    return pose_->wait_for_publishers(1, timeout) && status_->wait_for_publishers(1, timeout) &&
           health_->wait_for_publishers(1, timeout);
  }
  // Whether `episode` reached `step` (or ended) within `timeout`.
  bool wait_for_step(std::uint64_t episode, int step, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] {
      const auto it = steps_.find(episode);
      return (it != steps_.end() && it->second >= step) || statuses_.count(episode) > 0;
    });
  }
  // Waits until no pose came for `quiet`; returns the episode's step then.
  int settled_step(std::uint64_t episode, std::chrono::milliseconds quiet) {
    for (;;) {
      std::this_thread::sleep_for(quiet / 4);
      std::lock_guard<std::mutex> lock(mutex_);
      if (Clock::now() - last_pose_ >= quiet) return steps_[episode];
    }
  }
  std::optional<daf_msgs::EpisodeStatus> status(std::uint64_t episode) {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = statuses_.find(episode);
    return it == statuses_.end() ? std::nullopt : std::optional(it->second);
  }
  // The status of `episode`, waiting up to `timeout` (it may trail the simulator's exit).
  std::optional<daf_msgs::EpisodeStatus> wait_status(std::uint64_t episode, std::chrono::milliseconds timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait_for(lock, timeout, [&] { return statuses_.count(episode) > 0; });
    const auto it = statuses_.find(episode);
    return it == statuses_.end() ? std::nullopt : std::optional(it->second);
  }
  // Whether the simulator reported an error containing `text` within `timeout`.
  bool wait_error(const std::string& text, std::chrono::milliseconds timeout) {
    const auto end = Clock::now() + timeout;
    while (errors_with(text) == 0)
      if (Clock::now() >= end) return false;
      else std::this_thread::sleep_for(20ms);
    return true;
  }
  // The simulator's health errors that contain `text`.
  int errors_with(const std::string& text) {
    std::lock_guard<std::mutex> lock(mutex_);
    int n = 0;
    for (const auto& e : errors_) n += e.find(text) != std::string::npos;
    return n;
  }

 private:
  std::unique_ptr<runtime::Subscriber<daf_msgs::Pose2D>> pose_;
  std::unique_ptr<runtime::Subscriber<daf_msgs::EpisodeStatus>> status_;
  std::unique_ptr<runtime::Subscriber<daf_msgs::ComponentHealth>> health_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::map<std::uint64_t, int> steps_;
  std::map<std::uint64_t, daf_msgs::EpisodeStatus> statuses_;
  std::vector<std::string> errors_;
  Clock::time_point last_pose_ = Clock::now();
};

// AgentAction as XCDR1 little-endian bytes, with any enum value: what no
// typed writer of a strict vendor can send. The layout of AgentAction.idl:
// header {stamp_ns int64, frame_id string, episode_id uint64, seq uint32},
// action (an enum: uint32), step uint32; each aligned to its size.
std::vector<unsigned char> raw_action(std::uint64_t episode, std::uint32_t action, std::uint32_t step) {
  std::vector<unsigned char> body;
  const auto put = [&body](std::uint64_t v, int bytes) {
    while (body.size() % static_cast<std::size_t>(bytes)) body.push_back(0);
    for (int i = 0; i < bytes; ++i) body.push_back(static_cast<unsigned char>(v >> (8 * i)));
  };
  put(1, 8);  // stamp_ns
  put(1, 4);  // frame_id: length 1 (the terminating NUL)
  body.push_back(0);
  put(episode, 8);
  put(0, 4);  // seq
  put(action, 4);
  put(step, 4);
  return runtime::cdr_le(body);
}

daf_msgs::AgentAction action_for(std::uint64_t episode, std::uint32_t step) {
  daf_msgs::AgentAction a;
  a.header().stamp_ns(1);
  a.header().episode_id(episode);
  a.action(daf_msgs::TURN_LEFT);
  a.step(step);
  return a;
}

class Kit {
 public:
  Kit(const ConformOptions& o, const runtime::NodeOptions& node_options, std::ostream& out)
      : o_(o), node_(node_options), raw_node_(node_options), out_(out) {}

  int run() {
    const auto t0 = Clock::now();
    normal();
    ignored_actions();
    late_join();
    vanish_and_return();
    int passed = 0;
    for (const auto& c : clauses_) passed += c.passed;
    out_ << "conform: " << passed << " of " << clauses_.size() << " clauses passed in "
         << std::chrono::duration<double>(Clock::now() - t0).count() << " s (logs and records in " << o_.out << "/)\n";
    return passed == static_cast<int>(clauses_.size()) ? 0 : 1;
  }

 private:
  // One simulator run of one episode (seeds differ per case, so episode ids
  // do), once the kit's readers of this case have matched it: a fast agent
  // can play a whole episode in 40 ms, before a slower discovery.
  std::unique_ptr<Child> start_sim(const std::string& name) {
    observer_ = std::make_unique<Observer>(node_);
    const auto records = fs::path(o_.out) / (name + ".jsonl");
    fs::remove(records);
    fs::remove(fs::path(records.string() + ".playing"));
    seed_ = o_.seed + cases_++;
    const std::vector<std::string> argv{launch::executable_dir() + "/daf_sim_bridge", "--config", o_.config,
                                        "--set", "episodes=1", "--set", "seed=" + std::to_string(seed_),
                                        "--set", "records=" + records.string(), "--set", "max_steps=" + std::to_string(o_.max_steps),
                                        "--set", "step_timeout=" + std::to_string(o_.step_timeout_s),
                                        "--set", "start_timeout=" + std::to_string(o_.start_timeout_s),
                                        "--set", "wait_for_agent=" + std::to_string(o_.wait_for_agent_s), "--set", "labels=false"};
    auto sim = std::make_unique<Child>(argv, fs::path(o_.out) / (name + "_sim.log"));
    if (!observer_->wait_matched(30s)) out_ << "conform: " << name << ": the simulator's writers were not discovered within 30 s\n";
    return sim;
  }
  std::unique_ptr<Child> start_agent(const std::string& log_name) {
    return std::make_unique<Child>(o_.agent, fs::path(o_.out) / (log_name + "_agent.log"));
  }
  std::uint64_t episode_id() const { return seed_ * 100000 + 1; }  // the embedded simulator's id of episode 0

  void add(const std::string& name, bool passed, const std::string& detail) {
    clauses_.push_back({name, passed, detail});
    out_ << (passed ? "pass  " : "FAIL  ") << name << (detail.empty() ? "" : ": " + detail) << std::endl;
  }

  // The simulator's record of the case's episode, after it exited.
  std::optional<nlohmann::json> finish(const std::string& name, Child& sim) {
    if (!sim.exited(std::chrono::milliseconds(static_cast<long>(o_.case_timeout_s * 1000)))) {
      add(name + ": the simulator ends the run", false, "still running after " + std::to_string(o_.case_timeout_s) + " s");
      return std::nullopt;
    }
    std::ifstream in(fs::path(o_.out) / (name + ".jsonl"));
    std::string line;
    if (!sim.exited_zero() || !std::getline(in, line)) {
      add(name + ": the simulator ends the run", false, sim.exit_text() + ", see " + name + "_sim.log");
      return std::nullopt;
    }
    return nlohmann::json::parse(line);
  }

  // Played to a normal end: found, claims exhausted or max steps.
  static bool ended_normally(const nlohmann::json& record) {
    const std::string reason = record["outcome"]["reason"];
    return reason == "found" || reason == "claims_exhausted" || reason == "max_steps";
  }
  static std::string outcome(const nlohmann::json& record) {
    return record["outcome"]["reason"].get<std::string>() + " after " + std::to_string(record["outcome"]["actions"].get<int>()) +
           " actions";
  }
  // The torso's slides in the record: every torso action moved the camera
  // (height_adjustments) or met an end (torso_limits), and the camera's
  // height changed exactly at the slides. An agent that never slides passes.
  static int torso_actions(const nlohmann::json& record) {
    int n = 0;
    for (const auto& a : record.at("actions")) n += a == "torso_up" || a == "torso_down";
    return n;
  }
  static bool torso_accounted(const nlohmann::json& record) {
    const auto& o = record.at("outcome");
    const auto& h = record.value("camera_heights", nlohmann::json::array());
    int changes = 0;
    for (std::size_t k = 1; k < h.size(); ++k) changes += h[k].get<double>() != h[k - 1].get<double>();
    return o.value("height_adjustments", 0) + o.value("torso_limits", 0) == torso_actions(record) && changes == o.value("height_adjustments", 0);
  }
  static std::string torso_text(const nlohmann::json& record) {
    const int n = torso_actions(record);
    if (n == 0) return "the agent never used the torso";
    const auto& o = record.at("outcome");
    return std::to_string(n) + " torso actions: " + std::to_string(o.value("height_adjustments", 0)) + " slides, " +
           std::to_string(o.value("torso_limits", 0)) + " at an end";
  }
  static int ignored(const nlohmann::json& record, const std::string& kind) {
    return record["ignored_actions"].value(kind, 0);
  }

  void normal() {
    auto sim = start_sim("normal");
    auto agent = start_agent("normal");
    const auto record = finish("normal", *sim);
    if (!record) return;
    add("normal: the agent plays an episode to its end", ended_normally(*record), outcome(*record));
    add("normal: every action answers the current step (none ignored)", record->at("ignored_actions").empty(),
        record->at("ignored_actions").dump());
    add("normal: each torso action slid the camera or was counted at an end of its range", torso_accounted(*record), torso_text(*record));
    const auto status = observer_->wait_status(episode_id(), 5s);
    add("normal: the episode status is published and agrees with the record",
        status && status->done() && status->steps() == record->at("outcome")["actions"].get<unsigned>() &&
            status->success() == record->at("outcome")["success"].get<bool>(),
        status ? "steps " + std::to_string(status->steps()) + ", reason " + status->reason() : "no status seen");
  }

  // An agent may end an episode before the kit could stop it (a claim at
  // step 1): such a case is played again on the next seed, up to 3 times.
  void ignored_actions() {
    for (int attempt = 1; attempt <= 3 && !ignored_actions(attempt == 3); ++attempt) {
    }
  }
  void vanish_and_return() {
    for (int attempt = 1; attempt <= 3 && !vanish_and_return(attempt == 3); ++attempt) {
    }
  }

  // Duplicate, stale, future and invalid actions at step 2 of an episode whose
  // steps 0 and 1 the kit answered itself (valid turns); then the agent
  // joins and plays on. No race with an agent that plays 7 ms a step.
  bool ignored_actions(bool last) {
    const std::string name = "ignored";
    auto action = node_.make_publisher<daf_msgs::AgentAction>("action", "command");
    runtime::RawWriter raw(raw_node_, "action", "daf_msgs::AgentAction", "command");
    auto sim = start_sim(name);
    const auto id = episode_id();
    const auto wait = std::chrono::milliseconds(static_cast<long>(o_.case_timeout_s * 1000));
    bool ok = action->wait_for_subscribers(1, 30s) && raw.wait_for_readers(1, 30s);
    for (std::uint32_t k = 0; ok && k < 2; ++k)
      ok = observer_->wait_for_step(id, static_cast<int>(k), wait) && !observer_->status(id) && action->publish(action_for(id, k));
    ok = ok && observer_->wait_for_step(id, 2, wait) && !observer_->status(id);
    if (!ok) {
      if (last) add(name + ": the kit plays steps 0 and 1 itself", false, "the simulator did not reach step 2 (see " + name + "_sim.log)");
      return false;
    }
    // One at a time: health is latched (keep-last 1), a burst of reports could overwrite one.
    const std::uint32_t k = 2;
    (void)action->publish(action_for(id, k - 1));  // duplicate: a warning only, nothing to wait for
    std::this_thread::sleep_for(300ms);
    (void)action->publish(action_for(id, k - 2));  // stale_step
    observer_->wait_error("(stale_step)", 3s);
    (void)action->publish(action_for(id + 7777, k));  // stale_episode: an episode not being played
    observer_->wait_error("(stale_episode)", 3s);
    (void)action->publish(action_for(id, k + 5));  // future_step
    observer_->wait_error("(future_step)", 3s);
    (void)raw.write(raw_action(id, 99, k));  // invalid
    observer_->wait_error("action 99", 3s);
    auto agent = start_agent(name);  // joins at step 2
    const auto record = finish(name, *sim);
    if (!record) return true;
    add(name + ": the episode is unharmed by them (played to its end)", ended_normally(*record), outcome(*record));
    add(name + ": a duplicate of the last step's action is ignored, counted and only logged as a warning",
        ignored(*record, "duplicate") == 1 && observer_->errors_with("(duplicate)") == 0,
        "ignored_actions " + record->at("ignored_actions").dump());
    for (const std::string kind : {"stale_step", "stale_episode", "future_step"})
      add(name + ": an action of " + (kind == "stale_step" ? "an earlier step" : kind == "future_step" ? "a later step" : "another episode") +
              " is ignored, counted as " + kind + " and reported on ComponentHealth",
          ignored(*record, kind) == 1 && observer_->errors_with("(" + kind + ")") >= 1,
          "counted " + std::to_string(ignored(*record, kind)) + ", health errors " + std::to_string(observer_->errors_with("(" + kind + ")")));
    add(name + ": an action with an unknown enum value (raw CDR, 99) is ignored, counted as invalid and reported",
        ignored(*record, "invalid") == 1 && observer_->errors_with("action 99") >= 1,
        "counted " + std::to_string(ignored(*record, "invalid")) + ", health errors " + std::to_string(observer_->errors_with("action 99")));
    return true;
  }

  void late_join() {
    auto sim = start_sim("late_join");
    std::this_thread::sleep_for(std::chrono::milliseconds(static_cast<long>(o_.join_delay_s * 1000)));
    auto agent = start_agent("late_join");
    const auto record = finish("late_join", *sim);
    if (!record) return;
    add("late join: an agent started " + std::to_string(static_cast<int>(o_.join_delay_s)) + " s after the simulator plays the episode",
        ended_normally(*record), outcome(*record));
  }

  // The agent is frozen at step 1 or later, killed (SIGKILL), and started again.
  bool vanish_and_return(bool last) {
    const std::string name = "vanish";
    auto sim = start_sim(name);
    auto agent = start_agent(name);
    const auto id = episode_id();
    const bool seen = observer_->wait_for_step(id, 1, std::chrono::milliseconds(static_cast<long>(o_.case_timeout_s * 1000)));
    agent->signal_tree(SIGSTOP);
    const int step = seen ? observer_->settled_step(id, 300ms) : -1;
    if (!seen || observer_->status(id)) {
      agent->signal_tree(SIGCONT);
      if (last) add(name + ": the kit can stop the agent mid-episode", false, "in 3 episodes the episode ended before the agent could be stopped");
      return false;
    }
    agent->signal_tree(SIGKILL);  // frozen: none can restart another
    agent->exited(5000ms);
    std::this_thread::sleep_for(1s);
    const bool waited = !observer_->status(id);
    auto again = start_agent(name + "_again");
    const auto record = finish(name, *sim);
    if (!record) return true;
    add(name + ": the simulator waits for a vanished agent, and the agent that comes back finishes the episode",
        waited && ended_normally(*record) && record->at("outcome")["actions"].get<int>() >= step,
        "killed at step " + std::to_string(step) + "; " + outcome(*record));
    return true;
  }

  const ConformOptions& o_;
  runtime::Node node_, raw_node_;
  std::unique_ptr<Observer> observer_;  // new readers for each case's simulator
  std::ostream& out_;
  std::vector<Clause> clauses_;
  std::uint64_t seed_ = 0;
  int cases_ = 0;
};

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (auto at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) s.replace(at, from.size(), to);
  return s;
}

}  // namespace

int conform(const ConformOptions& options, std::ostream& out) {
  if (options.agent.empty()) throw ConfigError("sim conform: give the agent's command after --, e.g. -- ./my_agent {domain} {prefix}");
  if (!fs::is_regular_file(options.config)) throw ConfigError("sim conform: --config " + options.config + " is not a file");
  // The kit's own domain and prefix unless --domain / --prefix (or the environment) name them.
  auto node_options = runtime::NodeOptions::from_environment("conform");
  if (!std::getenv("DAF_DOMAIN_ID")) node_options.domain_id = 1 + static_cast<int>(static_cast<unsigned>(getpid()) % 232u);
  if (!std::getenv("DAF_TOPIC_PREFIX")) node_options.topic_prefix = "conform" + std::to_string(getpid()) + "/";
  setenv("DAF_DOMAIN_ID", std::to_string(node_options.domain_id).c_str(), 1);
  setenv("DAF_TOPIC_PREFIX", node_options.topic_prefix.c_str(), 1);
  ConformOptions o = options;
  std::string command;
  for (auto& a : o.agent) {
    a = replace_all(replace_all(a, "{domain}", std::to_string(node_options.domain_id)), "{prefix}", node_options.topic_prefix);
    command += (command.empty() ? "" : " ") + a;
  }
  fs::create_directories(o.out);
  out << "conform: agent '" << command << "' against daf_sim_bridge on domain " << node_options.domain_id << ", prefix '"
      << node_options.topic_prefix << "', transport " << node_options.transport << std::endl;
  return Kit(o, node_options, out).run();
}

namespace {

struct ConformCommand final : CommandFamily {
  ConformOptions o;
  void add(CLI::App& app, std::function<int()>& action) override {
    auto* c = app.get_subcommand("sim")->add_subcommand("conform", "Play the simulator contract's cases against an agent: one line per clause, passed or failed");
    c->add_option("--config", o.config, "the simulator's episode settings")->capture_default_str();
    c->add_option("--seed", o.seed, "seed of the first case's episode (each case takes the next)")->capture_default_str();
    c->add_option("--max-steps", o.max_steps, "actions per episode at most")->capture_default_str();
    c->add_option("--step-timeout", o.step_timeout_s, "the simulator's wait for each action, in seconds")->capture_default_str();
    c->add_option("--start-timeout", o.start_timeout_s, "the simulator's wait for the first action")->capture_default_str();
    c->add_option("--wait-for-agent", o.wait_for_agent_s, "the simulator's wait for an action writer")->capture_default_str();
    c->add_option("--join-delay", o.join_delay_s, "seconds the late joiner starts after the simulator")->capture_default_str();
    c->add_option("--out", o.out, "logs and records")->capture_default_str();
    c->add_option("agent", o.agent, "the agent's command, after --; {domain} and {prefix} are replaced")->required();
    c->footer(
        "Each case starts daf_sim_bridge (one episode) and the agent, each in a process group of its own;\n"
        "the agent also gets DAF_DOMAIN_ID and DAF_TOPIC_PREFIX. Exit 1 if a clause failed.\n"
        "  dafctl sim conform -- build/release/bin/cyclone_agent {domain} {prefix} 1 120\n"
        "  dafctl sim conform -- dafctl launch config/launch/agent_side.yaml");
    c->callback([this, &action] { action = [this] { return conform(o, std::cout); }; });
  }
};

}  // namespace

DAFCTL_COMMAND_FAMILY(ConformCommand, 55)

}  // namespace daf::dafctl
