#include "support/process.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

namespace daf::test {

double now_epoch_s() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

ProcessResult run_process(const std::vector<std::string>& argv, double timeout_s,
                          const std::vector<std::string>& extra_env) {
  char path[] = "/tmp/daf_test_out_XXXXXX";
  const int fd = mkstemp(path);
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(fd, STDOUT_FILENO);
    dup2(fd, STDERR_FILENO);
    for (const auto& e : extra_env) putenv(strdup(e.c_str()));
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execv(args[0], args.data());
    _exit(127);
  }
  close(fd);
  ProcessResult r;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  int status = 0;
  for (;;) {
    if (waitpid(pid, &status, WNOHANG) == pid) {
      r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      break;
    }
    if (std::chrono::steady_clock::now() > deadline) {
      kill(pid, SIGTERM);
      std::this_thread::sleep_for(std::chrono::seconds(3));
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  r.output = ss.str();
  unlink(path);
  return r;
}

namespace {

std::vector<int> pids(bool include_self) {
  std::vector<int> out;
  DIR* d = opendir("/proc");
  while (dirent* e = readdir(d)) {
    const int pid = std::atoi(e->d_name);
    if (pid > 0 && (include_self || pid != getpid())) out.push_back(pid);
  }
  closedir(d);
  return out;
}

std::string read_all(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

std::vector<int> processes_with_env(const std::string& needle) {
  std::vector<int> out;
  for (const int pid : pids(false)) {
    const std::string env = read_all("/proc/" + std::to_string(pid) + "/environ");
    std::stringstream ss(env);
    for (std::string var; std::getline(ss, var, '\0');)
      if (var == needle) {
        out.push_back(pid);
        break;
      }
  }
  return out;
}

namespace {

std::vector<std::string> unmapped_shm_files(double since) {
  std::set<std::string> mapped;
  for (const int pid : pids(true)) {  // this process's own files count as in use
    std::stringstream maps(read_all("/proc/" + std::to_string(pid) + "/maps"));
    for (std::string line; std::getline(maps, line);) {
      const auto at = line.find("/dev/shm/");
      if (at != std::string::npos) mapped.insert(line.substr(at + 9, line.find(' ', at) - at - 9));
    }
  }
  std::vector<std::string> leaked;
  DIR* d = opendir("/dev/shm");
  while (dirent* e = readdir(d)) {
    const std::string name = e->d_name;
    if (name.find("fastrtps_") == std::string::npos) continue;
    struct stat st {};
    if (stat(("/dev/shm/" + name).c_str(), &st) != 0 || st.st_ctime + 1 < since) continue;
    // A segment is mapped while in use; its _el lock file and port files
    // belong to a live segment or port of the same name stem.
    std::string stem = name;
    for (const char* suffix : {"_el", "_mutex"})
      if (stem.size() > std::strlen(suffix) && stem.compare(stem.size() - std::strlen(suffix), std::string::npos, suffix) == 0)
        stem.erase(stem.size() - std::strlen(suffix));
    if (stem.rfind("sem.", 0) == 0) stem.erase(0, 4);
    if (!mapped.count(stem) && !mapped.count(name)) leaked.push_back(name);
  }
  closedir(d);
  return leaked;
}

}  // namespace

bool& shm_is_private() {
  static bool is_private = false;
  return is_private;
}

std::vector<std::string> leaked_shm_files(double since) {
  // Files of tests running in parallel may appear between the two scans of
  // one pass: only a file unmapped in two passes apart counts as leaked.
  const auto first = unmapped_shm_files(since);
  if (first.empty()) return first;
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const auto second = unmapped_shm_files(since);
  std::vector<std::string> both;
  for (const auto& f : first)
    if (std::find(second.begin(), second.end(), f) != second.end()) both.push_back(f);
  return both;
}

int spawn_process(const std::string& executable, const std::vector<std::string>& args) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv{const_cast<char*>(executable.c_str())};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(executable.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

int signal_and_wait(int pid, int sig) {
  kill(pid, sig);
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace daf::test
