#include "daf/runtime/domain_lease.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <stdexcept>
#include <string>

#include "daf/runtime/dds_names.hpp"

namespace daf::runtime {

int lease_free_domain(std::size_t start) {
  const char* env = std::getenv("DAF_TEST_DOMAIN_DIR");
  const std::string dir = env && *env ? env : "/tmp/daf_test_domains";
  ::mkdir(dir.c_str(), 01777);
  ::chmod(dir.c_str(), 01777);  // shared by every user's tests and stacks
  for (int i = 0; i < kMaxDomainId; ++i) {
    const int domain = 1 + static_cast<int>((start + static_cast<std::size_t>(i)) % kMaxDomainId);
    const std::string file = dir + "/domain_" + std::to_string(domain) + ".lock";
    const int fd = ::open(file.c_str(), O_RDWR | O_CREAT, 0666);  // no O_CLOEXEC: children hold it too
    if (fd < 0) throw std::runtime_error("cannot open the domain lease " + file);
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) return domain;
    ::close(fd);
  }
  throw std::runtime_error("every DDS domain 1.." + std::to_string(kMaxDomainId) + " is held on this host (" + dir + ")");
}

}  // namespace daf::runtime
