#include "eval_jobs.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "daf/config/config.hpp"
#include "daf/io/atomic_file.hpp"
#include "evaluation.hpp"

extern char** environ;

namespace daf::dafctl {

namespace fs = std::filesystem;
using config::ConfigError;

namespace {

// Part j's environment: this one's with topics of its own (each part
// leases a DDS domain of its own, as eval-nav does without DAF_DOMAIN_ID).
std::vector<std::string> part_environment(std::size_t j) {
  const char* prefix = std::getenv("DAF_TOPIC_PREFIX");
  const std::string base = prefix ? prefix : "evalnav" + std::to_string(getpid()) + "/";
  std::vector<std::string> env;
  for (char** e = environ; *e; ++e)
    if (std::strncmp(*e, "DAF_TOPIC_PREFIX=", 17) != 0) env.emplace_back(*e);
  env.push_back("DAF_TOPIC_PREFIX=" + base + "job" + std::to_string(j) + "/");
  return env;
}

std::vector<char*> c_strings(std::vector<std::string>& v) {
  std::vector<char*> p;
  for (auto& s : v) p.push_back(s.data());
  p.push_back(nullptr);
  return p;
}

// Starts argv with its output to `log`, the signals eval-nav blocks unblocked.
pid_t spawn(std::vector<std::string> argv, std::vector<std::string> env, const std::string& log) {
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&files, STDOUT_FILENO, STDERR_FILENO);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none;
  sigemptyset(&none);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK);
  pid_t pid = -1;
  auto a = c_strings(argv), e = c_strings(env);
  const int err = posix_spawn(&pid, a[0], &files, &attr, a.data(), e.data());
  posix_spawnattr_destroy(&attr);
  posix_spawn_file_actions_destroy(&files);
  if (err != 0) throw ConfigError("eval-nav --jobs: cannot start " + argv[0] + ": " + std::strerror(err));
  return pid;
}

// Each part's exit code (128 + the signal for one killed); a SIGINT or
// SIGTERM to this process is passed on to the parts still running.
std::vector<int> wait_all(const std::vector<pid_t>& pids) {
  sigset_t stop, old;
  sigemptyset(&stop);
  sigaddset(&stop, SIGINT);
  sigaddset(&stop, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop, &old);
  std::vector<int> codes(pids.size(), -1);
  for (std::size_t left = pids.size(); left > 0;) {
    for (std::size_t i = 0; i < pids.size(); ++i) {
      int status = 0;
      if (codes[i] != -1 || waitpid(pids[i], &status, WNOHANG) != pids[i]) continue;
      codes[i] = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      --left;
    }
    const timespec tick{0, 200'000'000};
    if (left > 0 && sigtimedwait(&stop, nullptr, &tick) > 0)
      for (std::size_t i = 0; i < pids.size(); ++i)
        if (codes[i] == -1) kill(pids[i], SIGINT);
  }
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
  return codes;
}

}  // namespace

nlohmann::json run_eval_jobs(std::size_t jobs, const sim::Shard& shard, const std::string& out, const PartCommand& command) {
  const fs::path dir = fs::path(out) / "jobs";
  fs::remove_all(dir);
  std::vector<std::string> parts;
  std::vector<sim::Shard> shards;
  std::vector<pid_t> pids;
  for (std::size_t j = 0; j < jobs; ++j) {
    shards.push_back({shard.index + shard.count * j, shard.count * jobs});
    parts.push_back((dir / std::to_string(j)).string());
    fs::create_directories(parts.back());
    pids.push_back(spawn(command(shards.back(), parts.back()), part_environment(j), parts.back() + "/eval-nav.log"));
    std::fprintf(stderr, "eval-nav: part %s of the episodes in %s (log %s/eval-nav.log)\n", shards.back().str().c_str(), parts.back().c_str(),
                 parts.back().c_str());
  }
  const auto codes = wait_all(pids);
  for (std::size_t j = 0; j < jobs; ++j)
    if (codes[j] != 0)
      throw ConfigError("eval-nav --jobs: part " + shards[j].str() + " ended with code " + std::to_string(codes[j]) + " (see " + parts[j] +
                        "/eval-nav.log)");
  fs::remove(fs::path(out) / "evaluation.json");  // the merge replaces it, as one run would
  auto result = merge_evaluations(parts, out, shard, /*side_by_side=*/true);
  result["jobs"] = jobs;
  io::write_file_atomically(out + "/evaluation.json", result.dump(2) + "\n");
  return result;
}

}  // namespace daf::dafctl
