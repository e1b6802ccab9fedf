#pragma once
// Runs the components of a launch file as child processes and supervises them:
// one poll() loop over a signalfd and the children's output pipes, restarts
// with back-off, orderly shutdown (SIGTERM, then SIGKILL after a timeout).
#include <unistd.h>

#include <chrono>
#include <string>
#include <vector>

#include "launch_file.hpp"

namespace daf::launch {

struct SupervisorOptions {
  // Run after all children are reaped so no Fast DDS shared-memory file of a
  // dead process is left behind. Empty, or a program not found: skipped.
  std::string shm_clean_command = "fastdds shm clean";
  bool color = false;              // ANSI colours for the "[name] " prefixes
  int output_fd = STDOUT_FILENO;   // where prefixed lines go (not owned)
};

class Supervisor {
 public:
  explicit Supervisor(LaunchSpec spec, SupervisorOptions options = {});
  ~Supervisor();  // kills and reaps any child still running
  Supervisor(const Supervisor&) = delete;
  Supervisor& operator=(const Supervisor&) = delete;

  // Starts every component and supervises until the launch ends. Returns the
  // process exit code: 0, 1 (a required component failed, or a child did not
  // stop cleanly on SIGINT/SIGTERM), or a shutdown_on_exit child's code.
  // Call once. Blocks SIGINT/SIGTERM/SIGCHLD while running, restores them after.
  int run();

 private:
  using Clock = std::chrono::steady_clock;
  enum class Cause { None, Signal, RequiredFailure, ShutdownOnExit };
  struct Child {
    std::size_t index = 0;   // into spec_.components
    std::string prefix;      // "[name] ", maybe coloured
    pid_t pid = -1;          // > 0 while running
    int out = -1;            // read end of its stdout+stderr pipe
    std::string partial;     // output after the last newline
    int restarts = 0;
    bool waiting = false;    // a restart is pending
    Clock::time_point restart_at;
    bool done = false;       // ended for good
  };

  const ComponentSpec& spec_of(const Child& c) const { return spec_.components[c.index]; }
  void spawn(Child& c);
  std::vector<std::string> child_env(const ComponentSpec& s) const;
  void read_output(Child& c, bool until_empty);
  void close_output(Child& c);
  void write_line(const std::string& prefix, const std::string& line) const;
  void log(const std::string& message) const;
  void on_signal(int sig);
  void reap();
  void on_exit(Child& c, int status);
  void begin_stop(Cause cause, int exit_code);
  void signal_running(int sig);
  void on_timers();
  int poll_timeout_ms() const;
  bool finished() const;
  int exit_code() const;
  void kill_all_now() noexcept;
  void clean_shm() const noexcept;
  void clean_domain_ports() const noexcept;  // shm_cleanup.hpp: what fastdds shm clean misses

  LaunchSpec spec_;
  SupervisorOptions options_;
  std::vector<Child> children_;
  std::string launch_prefix_;
  bool started_ = false;
  bool stopping_ = false;
  bool killed_ = false;    // SIGKILL already sent to everything running
  bool unclean_ = false;   // a child did not stop cleanly during the stop
  Cause cause_ = Cause::None;
  int exit_code_ = 0;
  Clock::time_point stop_deadline_;
};

}  // namespace daf::launch
