// main() of the multi-process tests: before any test (and any thread) starts,
// the process enters a mount namespace of its own with a fresh tmpfs on
// /dev/shm. Fast DDS keeps its shared-memory segments, ports and their locks
// there, so everything this test and its children create, use, leak or
// clean ('fastdds shm clean' after a launch) is theirs alone: a test beside
// it can neither see nor remove them. Needs root (CAP_SYS_ADMIN), as CI is;
// without it the test runs on the machine's /dev/shm and says so.
#include <gtest/gtest.h>
#include <sched.h>
#include <sys/mount.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <string>
#include <iostream>

#include "support/process.hpp"

namespace daf::test {

bool enter_private_shm() {
  if (::unshare(CLONE_NEWNS) != 0) return false;
  // Private: the tmpfs below must not propagate back to the machine's namespace.
  if (::mount(nullptr, "/", nullptr, MS_REC | MS_PRIVATE, nullptr) != 0) return false;
  return ::mount("daf_test_shm", "/dev/shm", "tmpfs", MS_NOSUID | MS_NODEV, "mode=1777") == 0;
}

}  // namespace daf::test

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  // DAF_TEST_SHARED_SHM=1: the machine's /dev/shm, for the ablation of this
  // isolation in the flakiness benchmark (tools/flakiness.sh --shared-shm).
  if (const char* shared = std::getenv("DAF_TEST_SHARED_SHM"); shared && std::string(shared) == "1")
    std::cerr << "DAF_TEST_SHARED_SHM=1: on the machine's /dev/shm\n";
  else if (!daf::test::enter_private_shm())
    std::cerr << "warning: no private /dev/shm for this test (" << std::strerror(errno)
              << "; root is needed): shared-memory checks may see other tests' files\n";
  else
    daf::test::shm_is_private() = true;
  return RUN_ALL_TESTS();
}
