#include "shm_cleanup.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <chrono>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

namespace daf::launch {
namespace {

namespace fs = std::filesystem;

// Every /dev/shm file some live process has mapped.
std::set<std::string> mapped_files(const std::string& shm_dir) {
  std::set<std::string> out;
  std::error_code ec;
  for (const auto& p : fs::directory_iterator("/proc", ec)) {
    const auto name = p.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream maps(p.path() / "maps");
    for (std::string line; std::getline(maps, line);) {
      const auto at = line.find(shm_dir + "/");
      if (at != std::string::npos) out.insert(fs::path(line.substr(at)).filename().string());
    }
  }
  return out;
}

// True when nobody holds the lock file (or there is none).
bool lock_free(const fs::path& lock) {
  const int fd = ::open(lock.c_str(), O_RDONLY);
  if (fd < 0) return true;
  const bool free = ::flock(fd, LOCK_EX | LOCK_NB) == 0;
  if (free) ::flock(fd, LOCK_UN);
  ::close(fd);
  return free;
}

}  // namespace

std::vector<std::string> remove_unused_domain_ports(int domain_id, const std::string& shm_dir) {
  const int first = 7400 + 250 * domain_id, last = first + 249;
  static const std::regex port_file("^(sem\\.)?fastrtps_port([0-9]+)(_el|_mutex)?$");
  std::set<int> ports;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(shm_dir, ec)) {
    std::smatch m;
    const auto name = e.path().filename().string();
    if (!std::regex_match(name, m, port_file)) continue;
    const int port = std::stoi(m[2].str());
    if (port >= first && port <= last) ports.insert(port);
  }
  std::vector<std::string> removed;
  if (ports.empty()) return removed;
  const auto mapped = mapped_files(shm_dir);
  for (const int port : ports) {
    const std::string base = "fastrtps_port" + std::to_string(port);
    if (mapped.count(base) || !lock_free(fs::path(shm_dir) / (base + "_el"))) continue;
    for (const auto& f : {base, base + "_el", "sem." + base + "_mutex"})
      if (fs::remove(fs::path(shm_dir) / f, ec)) removed.push_back(f);
  }
  return removed;
}

std::vector<std::string> remove_unused_datasharing_files(const std::string& shm_dir, double min_age_s) {
  std::vector<std::string> candidates;
  std::error_code ec;
  const auto now = fs::file_time_type::clock::now();
  for (const auto& e : fs::directory_iterator(shm_dir, ec)) {
    const auto name = e.path().filename().string();
    if (name.rfind("fast_datasharing_", 0) != 0) continue;
    const auto written = fs::last_write_time(e.path(), ec);
    if (ec || std::chrono::duration<double>(now - written).count() < min_age_s) continue;
    candidates.push_back(name);
  }
  std::vector<std::string> removed;
  if (candidates.empty()) return removed;
  const auto mapped = mapped_files(shm_dir);
  for (const auto& name : candidates)
    if (!mapped.count(name) && fs::remove(fs::path(shm_dir) / name, ec)) removed.push_back(name);
  return removed;
}

}  // namespace daf::launch
