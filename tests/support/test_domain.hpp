#pragma once
// Isolation of DDS tests that run in parallel: every test gets a domain id
// that no other test on this machine holds, and its own topic prefix, both
// exported for child processes.
//
// A domain is leased as daf/runtime/domain_lease.hpp says (a flock held
// until the test and everything it started have exited). A hash of the
// test's name and pid picks where the search starts, so tests spread over the ids.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <functional>
#include <string>

#include "daf/runtime/domain_lease.hpp"
#include "daf/runtime/node.hpp"

namespace daf::test {

inline std::size_t test_seed() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "none";
  return std::hash<std::string>{}(name) ^ (static_cast<std::size_t>(getpid()) * 2654435761u);
}

// A domain no other test or stack on this host holds (daf/runtime/domain_lease.hpp).
inline int claim_domain(std::size_t start) { return runtime::lease_free_domain(start); }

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
