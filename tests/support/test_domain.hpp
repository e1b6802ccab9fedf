#pragma once
// Isolation of DDS tests that run in parallel: every test gets its own domain
// id and topic prefix, derived from the test's name and the process id (as
// Fast DDS's own tests do), and exported for child processes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <functional>
#include <string>

#include "daf/runtime/node.hpp"

namespace daf::test {

inline std::size_t test_seed() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "none";
  return std::hash<std::string>{}(name) ^ (static_cast<std::size_t>(getpid()) * 2654435761u);
}

// 1..232: domain 0 is left to people running the stack by hand.
inline int test_domain() { return 1 + static_cast<int>(test_seed() % 232); }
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
