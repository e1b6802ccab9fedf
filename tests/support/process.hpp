#pragma once
// Child processes for multi-process tests: run a command with extra
// environment, capture its output to a file, wait with a timeout.
#include <string>
#include <vector>

namespace daf::test {

struct ProcessResult {
  int exit_code = -1;      // 128 + signal when killed; -1 on timeout (then killed)
  std::string output;      // stdout and stderr
};

ProcessResult run_process(const std::vector<std::string>& argv, double timeout_s,
                          const std::vector<std::string>& extra_env = {});

// Pids of live processes (other than this one) whose environment holds `needle`.
std::vector<int> processes_with_env(const std::string& needle);

// Fast DDS shared-memory files in /dev/shm that were created after `since`
// (seconds since the epoch) and that no live process maps: leaked files.
std::vector<std::string> leaked_shm_files(double since);

// True once this process runs on a /dev/shm of its own (support/isolated_main.cpp).
bool& shm_is_private();

double now_epoch_s();

// Starts `executable` with `args` (inheriting the environment, so the test's
// DAF_DOMAIN_ID and DAF_TOPIC_PREFIX) and returns its pid, without waiting.
int spawn_process(const std::string& executable, const std::vector<std::string>& args);

// Sends `sig` to a child and waits for it: its exit code, 128 + signal if killed.
int signal_and_wait(int pid, int sig);

// A whole file as text ("" when it cannot be read).
std::string read_text(const std::string& path);

}  // namespace daf::test
