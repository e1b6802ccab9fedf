#pragma once
// DDS domains leased on one host, so that stacks side by side (tests run in
// parallel, the tasks of a Slurm array on one node, two eval-navs) never
// share one: a stack in a domain of its own is found by no one else's
// discovery, and no one else's exit reaches its shared-memory ports (with
// Fast DDS 2.9, a process of another stack in the same domain that exits can
// leave a listener thread of ours spinning on its vanished segment, taking
// nothing more from its port: docs/reliability.md).
//
// A domain is leased by an exclusive flock on DIR/domain_N.lock (DIR is
// $DAF_TEST_DOMAIN_DIR or /tmp/daf_test_domains: the tests' directory, so
// tests and stacks draw from one pool). The descriptor stays open for the
// life of the process and is inherited by its children, so the domain stays
// taken until the process and everything it started have exited; a crashed
// process frees it by dying.
#include <cstddef>

namespace daf::runtime {

// The first free domain in 1..kMaxDomainId from `start` on (domain 0 is left
// to people running the stack by hand), leased until this process and its
// children exit; throws std::runtime_error when every one is held.
int lease_free_domain(std::size_t start);

}  // namespace daf::runtime
