#pragma once
// Isolation of DDS tests that run in parallel: every test gets a domain id
// that no other test on this machine holds, and its own topic prefix, both
// exported for child processes.
//
// A domain is claimed by an exclusive flock on DIR/domain_N.lock (DIR is
// $DAF_TEST_DOMAIN_DIR or /tmp/daf_test_domains). The descriptor is kept
// open for the life of the process and is inherited by its children, so a
// domain stays taken until the test and everything it started have exited;
// a crashed test frees it by dying. A hash of the test's name and pid picks
// where the search starts, so tests spread over the ids.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <functional>
#include <stdexcept>
#include <string>

#include "daf/runtime/node.hpp"

namespace daf::test {

inline std::size_t test_seed() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "none";
  return std::hash<std::string>{}(name) ^ (static_cast<std::size_t>(getpid()) * 2654435761u);
}

// The first free domain in 1..232 from `start` on (domain 0 is left to people
// running the stack by hand); throws when all are held.
inline int claim_domain(std::size_t start) {
  const char* env = std::getenv("DAF_TEST_DOMAIN_DIR");
  const std::string dir = env && *env ? env : "/tmp/daf_test_domains";
  ::mkdir(dir.c_str(), 01777);
  ::chmod(dir.c_str(), 01777);  // shared by every user's tests
  for (int i = 0; i < runtime::kMaxDomainId; ++i) {
    const int domain = 1 + static_cast<int>((start + static_cast<std::size_t>(i)) % runtime::kMaxDomainId);
    const std::string file = dir + "/domain_" + std::to_string(domain) + ".lock";
    const int fd = ::open(file.c_str(), O_RDWR | O_CREAT, 0666);  // no O_CLOEXEC: children hold it too
    if (fd < 0) throw std::runtime_error("cannot open the domain lock " + file);
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) return domain;
    ::close(fd);
  }
  throw std::runtime_error("every DDS domain 1.." + std::to_string(runtime::kMaxDomainId) + " is held by a running test");
}

// This process's domain, claimed on first use.
inline int test_domain() {
  static const int domain = claim_domain(test_seed());
  return domain;
}
inline std::string test_prefix() { return "t" + std::to_string(test_seed() % 100000000) + "/"; }

// Node options of this test, also exported as DAF_DOMAIN_ID / DAF_TOPIC_PREFIX.
inline runtime::NodeOptions isolated_options(const std::string& name = "test") {
  runtime::NodeOptions o;
  o.name = name;
  o.domain_id = test_domain();
  o.topic_prefix = test_prefix();
  setenv("DAF_DOMAIN_ID", std::to_string(o.domain_id).c_str(), 1);
  setenv("DAF_TOPIC_PREFIX", o.topic_prefix.c_str(), 1);
  return o;
}

}  // namespace daf::test
