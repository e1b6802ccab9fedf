#include "supervisor.hpp"

#include "shm_cleanup.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/signalfd.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iterator>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <thread>

extern char** environ;

namespace daf::launch {

namespace {

constexpr double kMaxBackoffS = 8.0;
constexpr std::size_t kMaxLine = 64 * 1024;  // longer lines are split, not buffered forever
constexpr auto kShmCleanTimeout = std::chrono::seconds(10);

[[noreturn]] void throw_errno(const std::string& what) {
  throw std::system_error(errno, std::generic_category(), what);
}

// Blocks the signals the loop reads from a signalfd; restores everything on
// destruction, so a supervisor run inside a larger process (tests) is harmless.
class SignalGuard {
 public:
  SignalGuard() {
    sigemptyset(&set_);
    for (const int sig : {SIGINT, SIGTERM, SIGCHLD}) sigaddset(&set_, sig);
    pthread_sigmask(SIG_BLOCK, &set_, &old_mask_);
    struct sigaction ignore {}, deflt {};
    ignore.sa_handler = SIG_IGN;
    deflt.sa_handler = SIG_DFL;
    sigaction(SIGPIPE, &ignore, &old_pipe_);  // a closed output must not kill us
    // An ignored signal is discarded, not queued: SIG_IGN (e.g. inherited by a
    // background job) would hide a stop request, and for SIGCHLD auto-reap children.
    sigaction(SIGCHLD, &deflt, &old_chld_);
    sigaction(SIGINT, &deflt, &old_int_);
    sigaction(SIGTERM, &deflt, &old_term_);
    fd_ = signalfd(-1, &set_, SFD_CLOEXEC | SFD_NONBLOCK);
    if (fd_ < 0) {
      const int e = errno;
      restore();
      errno = e;
      throw_errno("signalfd");
    }
  }
  ~SignalGuard() {
    // Discard what is still pending (e.g. a late Ctrl-C) so unblocking does not deliver it.
    signalfd_siginfo info{};
    while (::read(fd_, &info, sizeof info) == static_cast<ssize_t>(sizeof info)) {
    }
    ::close(fd_);
    restore();
  }
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;

  int fd() const { return fd_; }
  std::vector<int> read() const {
    std::vector<int> sigs;
    signalfd_siginfo info{};
    while (::read(fd_, &info, sizeof info) == static_cast<ssize_t>(sizeof info))
      sigs.push_back(static_cast<int>(info.ssi_signo));
    return sigs;
  }

 private:
  void restore() {
    sigaction(SIGPIPE, &old_pipe_, nullptr);
    sigaction(SIGCHLD, &old_chld_, nullptr);
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
    pthread_sigmask(SIG_SETMASK, &old_mask_, nullptr);
  }
  sigset_t set_{};
  sigset_t old_mask_{};
  struct sigaction old_pipe_ {}, old_chld_ {}, old_int_ {}, old_term_ {};
  int fd_ = -1;
};

std::vector<char*> c_strings(std::vector<std::string>& v) {
  std::vector<char*> out;
  for (auto& s : v) out.push_back(s.data());
  out.push_back(nullptr);
  return out;
}

// In the forked child: what every child needs before exec.
void reset_child_process() {
  setpgid(0, 0);  // own group: a terminal Ctrl-C reaches only the supervisor
  sigset_t none;
  sigemptyset(&none);
  sigprocmask(SIG_SETMASK, &none, nullptr);
  signal(SIGPIPE, SIG_DFL);  // ignored dispositions survive exec
  const int null_fd = open("/dev/null", O_RDWR);
  if (null_fd >= 0) dup2(null_fd, STDIN_FILENO);  // a background group must not read the tty
}

[[noreturn]] void exec_component(int out_fd, char* const argv[], char* const envp[]) {
  reset_child_process();
  dup2(out_fd, STDOUT_FILENO);
  dup2(out_fd, STDERR_FILENO);
  execve(argv[0], argv, envp);
  // Goes through the pipe, so it appears under the component's prefix.
  dprintf(STDERR_FILENO, "cannot execute %s: %s\n", argv[0], std::strerror(errno));
  _exit(127);
}

std::string seconds_text(double s) {
  std::ostringstream out;
  out << s;
  return out.str();
}

std::string describe(int status) {
  if (WIFEXITED(status)) return "exited with code " + std::to_string(WEXITSTATUS(status));
  const int sig = WTERMSIG(status);
  return "was killed by signal " + std::to_string(sig) + " (" + strsignal(sig) + ")";
}

int exit_code_of(int status) { return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status); }

// What a stop asks for: exit 0, death by SIGTERM/SIGINT, or a shell's 128+that.
bool stopped_cleanly(int status) {
  if (WIFSIGNALED(status)) return WTERMSIG(status) == SIGTERM || WTERMSIG(status) == SIGINT;
  const int code = WEXITSTATUS(status);
  return code == 0 || code == 128 + SIGTERM || code == 128 + SIGINT;
}

std::string colored(const std::string& text, int color, bool on) {
  if (!on) return text;
  return "\033[" + std::to_string(color) + "m" + text + "\033[0m";
}

std::string find_program(const std::string& name) {
  if (name.find('/') != std::string::npos) return access(name.c_str(), X_OK) == 0 ? name : "";
  const char* path = std::getenv("PATH");
  std::stringstream ss(path ? path : "/usr/local/bin:/usr/bin:/bin");
  for (std::string dir; std::getline(ss, dir, ':');) {
    const std::string candidate = (dir.empty() ? "." : dir) + "/" + name;
    struct stat st {};
    if (stat(candidate.c_str(), &st) == 0 && S_ISREG(st.st_mode) && access(candidate.c_str(), X_OK) == 0)
      return candidate;
  }
  return "";
}

}  // namespace

Supervisor::Supervisor(LaunchSpec spec, SupervisorOptions options)
    : spec_(std::move(spec)), options_(std::move(options)) {
  static constexpr int kPalette[] = {32, 33, 34, 35, 36, 92, 93, 94, 95, 96};
  launch_prefix_ = colored("[launch]", 1, options_.color) + " ";
  for (std::size_t i = 0; i < spec_.components.size(); ++i) {
    Child c;
    c.index = i;
    const int color = kPalette[i % (sizeof kPalette / sizeof kPalette[0])];
    c.prefix = colored("[" + spec_.components[i].name + "]", color, options_.color) + " ";
    children_.push_back(std::move(c));
  }
}

Supervisor::~Supervisor() { kill_all_now(); }

int Supervisor::run() {
  if (started_) throw std::logic_error("Supervisor::run() called twice");
  started_ = true;
  SignalGuard signals;
  // Runs before the guard above is undone: no child outlives run(), also on exceptions.
  struct Cleanup {
    Supervisor& s;
    ~Cleanup() {
      s.kill_all_now();
      s.clean_shm();
      s.clean_domain_ports();
    }
  } cleanup{*this};

  for (auto& c : children_) spawn(c);
  while (!finished()) {
    std::vector<pollfd> fds{{signals.fd(), POLLIN, 0}};
    std::vector<Child*> owners;
    for (auto& c : children_) {
      if (c.out < 0) continue;
      fds.push_back({c.out, POLLIN, 0});
      owners.push_back(&c);
    }
    if (poll(fds.data(), fds.size(), poll_timeout_ms()) < 0 && errno != EINTR) throw_errno("poll");
    // Output first, so a child's last lines come before the news of its exit.
    for (std::size_t i = 0; i < owners.size(); ++i)
      if (fds[i + 1].revents != 0) read_output(*owners[i], false);
    if ((fds[0].revents & POLLIN) != 0)
      for (const int sig : signals.read()) on_signal(sig);
    on_timers();
  }
  const int code = exit_code();
  log("all components have ended; exit code " + std::to_string(code));
  return code;
}

std::vector<std::string> Supervisor::child_env(const ComponentSpec& s) const {
  std::vector<std::string> env;
  for (char** e = environ; e != nullptr && *e != nullptr; ++e) env.emplace_back(*e);
  auto set = [&env](const std::string& key, const std::string& value) {
    const std::string head = key + "=";
    const auto it = std::find_if(env.begin(), env.end(), [&](const std::string& e) { return e.rfind(head, 0) == 0; });
    if (it != env.end())
      *it = head + value;
    else
      env.push_back(head + value);
  };
  set("DAF_DOMAIN_ID", std::to_string(spec_.domain_id));
  set("DAF_TOPIC_PREFIX", spec_.topic_prefix);
  set("DAF_TRANSPORT", spec_.transport);
  set("DAF_COMPONENT_NAME", s.name);
  set("DAF_FRAME_BYTES", std::to_string(spec_.frame_bytes));
  if (!spec_.discovery_server.empty()) set("ROS_DISCOVERY_SERVER", spec_.discovery_server);  // Fast DDS reads it
  if (!spec_.security_dir.empty()) {
    set("DAF_SECURITY_DIR", spec_.security_dir);
    set("DAF_SECURITY_IDENTITY", s.name);  // each component proves it is itself
  }
  for (const auto& [key, value] : s.env) set(key, value);
  return env;
}


void Supervisor::spawn(Child& c) {
  const ComponentSpec& s = spec_of(c);
  auto argv_text = command_line(s);
  auto env_text = child_env(s);
  const auto argv = c_strings(argv_text);
  const auto envp = c_strings(env_text);
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) throw_errno("pipe2");
  const pid_t pid = fork();
  if (pid < 0) {
    const int e = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    errno = e;
    throw_errno("fork");
  }
  if (pid == 0) exec_component(fds[1], argv.data(), envp.data());
  setpgid(pid, pid);  // also here, so a kill(-pid) right after fork finds the group
  ::close(fds[1]);
  fcntl(fds[0], F_SETFL, fcntl(fds[0], F_GETFL) | O_NONBLOCK);  // only our end: children keep blocking writes
  c.pid = pid;
  c.out = fds[0];
  c.waiting = false;
  log("started " + s.name + " (pid " + std::to_string(pid) + ")");
}

void Supervisor::read_output(Child& c, bool until_empty) {
  char buf[16 * 1024];
  do {
    const ssize_t n = ::read(c.out, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno == EAGAIN) return;
    if (n <= 0) {  // EOF: every writer is gone
      close_output(c);
      return;
    }
    c.partial.append(buf, static_cast<std::size_t>(n));
    std::size_t start = 0;
    for (std::size_t nl; (nl = c.partial.find('\n', start)) != std::string::npos; start = nl + 1)
      write_line(c.prefix, c.partial.substr(start, nl - start));
    c.partial.erase(0, start);
    if (c.partial.size() >= kMaxLine) {
      write_line(c.prefix, c.partial);
      c.partial.clear();
    }
  } while (until_empty);
}

void Supervisor::close_output(Child& c) {
  if (c.out < 0) return;
  if (!c.partial.empty()) write_line(c.prefix, c.partial);
  c.partial.clear();
  ::close(c.out);
  c.out = -1;
}

// One write per line: unbuffered, and lines of different children never interleave.
void Supervisor::write_line(const std::string& prefix, const std::string& line) const {
  const std::string text = prefix + line + "\n";
  for (std::size_t off = 0; off < text.size();) {
    const ssize_t n = ::write(options_.output_fd, text.data() + off, text.size() - off);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;  // nowhere to write to: drop rather than stall the stack
    off += static_cast<std::size_t>(n);
  }
}

void Supervisor::log(const std::string& message) const { write_line(launch_prefix_, message); }

void Supervisor::on_signal(int sig) {
  if (sig == SIGCHLD) return reap();
  const std::string name = sig == SIGINT ? "SIGINT" : "SIGTERM";
  if (!stopping_) {
    log("received " + name + "; stopping");
    begin_stop(Cause::Signal, 0);
  } else if (!killed_) {
    log("received " + name + " again; killing everything now");
    killed_ = true;
    signal_running(SIGKILL);
  }
}

void Supervisor::reap() {
  for (auto& c : children_) {
    if (c.pid <= 0) continue;
    siginfo_t info{};
    // Peek first: while the zombie exists its group id cannot be reused, so
    // killing the group clears out whatever it left behind and nothing else.
    if (waitid(P_PID, static_cast<id_t>(c.pid), &info, WEXITED | WNOHANG | WNOWAIT) != 0 || info.si_pid == 0)
      continue;
    kill(-c.pid, SIGKILL);
    int status = 0;
    while (waitpid(c.pid, &status, 0) < 0 && errno == EINTR) {
    }
    c.pid = -1;
    read_output(c, true);  // all it wrote is in the pipe by now
    close_output(c);
    on_exit(c, status);
  }
}

void Supervisor::on_exit(Child& c, int status) {
  const ComponentSpec& s = spec_of(c);
  const std::string what = s.name + " " + describe(status);
  c.done = true;
  if (stopping_) {
    if (!stopped_cleanly(status)) unclean_ = true;
    return log(what);
  }
  const bool clean = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  const bool restart = !clean && s.restart == RestartPolicy::OnFailure && c.restarts < s.max_restarts;
  // A component that ends the launch when it is done is still restarted when it fails.
  if (s.shutdown_on_exit && !restart) {
    log(what + "; stopping the launch (shutdown_on_exit)");
    return begin_stop(Cause::ShutdownOnExit, exit_code_of(status));
  }
  if (clean) return log(what);
  if (restart) {
    const double delay = std::min(s.backoff_s * std::pow(2.0, c.restarts), kMaxBackoffS);
    ++c.restarts;
    log(what + "; restarting in " + seconds_text(delay) + " s (" + std::to_string(c.restarts) + "/" +
        std::to_string(s.max_restarts) + ")");
    c.done = false;
    c.waiting = true;
    c.restart_at = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(delay));
    return;
  }
  const std::string why = s.restart == RestartPolicy::OnFailure ? "; no restarts left" : "";
  if (!s.required) return log(what + why + "; not required, continuing");
  log(what + why + "; it is required, stopping the launch");
  begin_stop(Cause::RequiredFailure, 1);
}

void Supervisor::begin_stop(Cause cause, int exit_code) {
  if (stopping_) return;
  stopping_ = true;
  cause_ = cause;
  exit_code_ = exit_code;
  for (auto& c : children_) {
    if (!c.waiting) continue;
    c.waiting = false;  // a pending restart is cancelled
    c.done = true;
  }
  stop_deadline_ = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double>(spec_.stop_timeout_s));
  signal_running(SIGTERM);
}

void Supervisor::signal_running(int sig) {
  for (const auto& c : children_)
    if (c.pid > 0 && kill(-c.pid, sig) != 0) kill(c.pid, sig);
}

void Supervisor::on_timers() {
  const auto now = Clock::now();
  if (stopping_ && !killed_ && now >= stop_deadline_) {
    std::string late;
    for (const auto& c : children_)
      if (c.pid > 0) late += (late.empty() ? "" : ", ") + spec_of(c).name;
    if (late.empty()) return;
    log(late + " did not stop within " + seconds_text(spec_.stop_timeout_s) + " s; sending SIGKILL");
    killed_ = true;
    signal_running(SIGKILL);
  }
  if (stopping_) return;
  for (auto& c : children_)
    if (c.waiting && now >= c.restart_at) spawn(c);
}

int Supervisor::poll_timeout_ms() const {
  std::optional<Clock::time_point> next;
  auto consider = [&next](Clock::time_point t) { next = next ? std::min(*next, t) : t; };
  if (stopping_ && !killed_) consider(stop_deadline_);
  for (const auto& c : children_)
    if (c.waiting) consider(c.restart_at);
  if (!next) return -1;
  const auto left = std::chrono::duration<double, std::milli>(*next - Clock::now()).count();
  return left <= 0 ? 0 : static_cast<int>(std::ceil(left));  // rounding up: no busy spin just before
}

bool Supervisor::finished() const {
  return std::all_of(children_.begin(), children_.end(), [](const Child& c) { return c.done; });
}

int Supervisor::exit_code() const {
  switch (cause_) {
    case Cause::Signal: return unclean_ ? 1 : 0;
    case Cause::RequiredFailure: return 1;
    case Cause::ShutdownOnExit: return exit_code_;
    case Cause::None: break;
  }
  return 0;
}

void Supervisor::kill_all_now() noexcept {
  for (auto& c : children_) {
    if (c.pid > 0) {
      kill(-c.pid, SIGKILL);
      kill(c.pid, SIGKILL);
      while (waitpid(c.pid, nullptr, 0) < 0 && errno == EINTR) {
      }
      c.pid = -1;
    }
    if (c.out >= 0) ::close(c.out);
    c.out = -1;
  }
}

void Supervisor::clean_domain_ports() const noexcept {
  if (options_.shm_clean_command.empty()) return;  // cleaning was turned off
  try {
    const auto removed = remove_unused_domain_ports(spec_.domain_id);
    if (!removed.empty())
      log("removed " + std::to_string(removed.size()) + " unused shared-memory port files of domain " + std::to_string(spec_.domain_id));
    const auto pools = remove_unused_datasharing_files();
    if (!pools.empty()) log("removed " + std::to_string(pools.size()) + " unused data-sharing files");
  } catch (const std::exception&) {
  }
}

void Supervisor::clean_shm() const noexcept {
  try {
    std::istringstream words(options_.shm_clean_command);
    std::vector<std::string> argv_text{std::istream_iterator<std::string>(words), {}};
    if (argv_text.empty()) return;
    argv_text[0] = find_program(argv_text[0]);
    if (argv_text[0].empty()) return;
    const auto argv = c_strings(argv_text);
    const pid_t pid = fork();
    if (pid < 0) return;
    if (pid == 0) {
      reset_child_process();
      const int null_fd = open("/dev/null", O_WRONLY);
      dup2(null_fd, STDOUT_FILENO);
      dup2(null_fd, STDERR_FILENO);
      execv(argv[0], argv.data());
      _exit(127);
    }
    // Bounded: a hung cleaner must not keep the launch from exiting.
    const auto deadline = Clock::now() + kShmCleanTimeout;
    while (waitpid(pid, nullptr, WNOHANG) == 0) {
      if (Clock::now() >= deadline) {
        kill(-pid, SIGKILL);
        kill(pid, SIGKILL);
        waitpid(pid, nullptr, 0);
        return;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  } catch (...) {
    // Best effort only.
  }
}

}  // namespace daf::launch
