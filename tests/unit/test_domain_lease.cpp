// Domain leases (daf/runtime/domain_lease.hpp) in a directory of the test's
// own: a held domain is skipped, a lease is held against other processes
// while its holder lives, and freed when the holder exits.
#include <gtest/gtest.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "daf/runtime/domain_lease.hpp"

namespace {

namespace fs = std::filesystem;

struct LeaseDir {
  fs::path dir = fs::temp_directory_path() / ("daf_lease_test_" + std::to_string(getpid()));
  LeaseDir() { setenv("DAF_TEST_DOMAIN_DIR", dir.c_str(), 1); }
  ~LeaseDir() {
    unsetenv("DAF_TEST_DOMAIN_DIR");
    fs::remove_all(dir);
  }
  // Whether another process could take domain d now (a child tries the lock).
  bool free_for_others(int d) const {
    const auto file = (dir / ("domain_" + std::to_string(d) + ".lock")).string();
    const pid_t pid = fork();
    if (pid == 0) {
      const int fd = ::open(file.c_str(), O_RDWR | O_CREAT, 0666);
      _exit(fd >= 0 && ::flock(fd, LOCK_EX | LOCK_NB) == 0 ? 0 : 1);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    return WIFEXITED(status) && WEXITSTATUS(status) == 0;
  }
};

TEST(DomainLease, AHeldDomainIsSkippedAndHeldAgainstOtherProcesses) {
  const LeaseDir leases;
  const int a = daf::runtime::lease_free_domain(9);  // 1 + 9 % 232
  const int b = daf::runtime::lease_free_domain(9);
  EXPECT_EQ(a, 10);
  EXPECT_EQ(b, 11);  // the next one: 10 is held (by this process, through another descriptor)
  EXPECT_FALSE(leases.free_for_others(a));
  EXPECT_FALSE(leases.free_for_others(b));
  EXPECT_TRUE(leases.free_for_others(12));
  EXPECT_EQ(daf::runtime::lease_free_domain(231), 232);  // the last id, then it wraps to 1
  EXPECT_EQ(daf::runtime::lease_free_domain(231), 1);
}

TEST(DomainLease, ALeaseEndsWithItsHoldersProcess) {
  const LeaseDir leases;
  const pid_t pid = fork();
  if (pid == 0) _exit(daf::runtime::lease_free_domain(40) == 41 ? 0 : 1);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  EXPECT_EQ(daf::runtime::lease_free_domain(40), 41);  // free again once the child is gone
}

}  // namespace
