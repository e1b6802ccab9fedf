#pragma once
// Fast DDS shared-memory port files of a domain that no process uses any
// more. `fastdds shm clean` finds zombies by their "_el" lock file; a port
// whose owner was killed can be left without one (seen after kill -9: the
// port file and its semaphore remain), and then nothing removes it. Port
// numbers follow the RTPS scheme, 7400 + 250 * domain + offset, so a
// launch, which owns its domain, can remove the unused ones of its range.
#include <string>
#include <vector>

namespace daf::launch {

// Removes /dev/shm/{fastrtps_portN, fastrtps_portN_el, sem.fastrtps_portN_mutex}
// for the ports N of `domain_id` that no live process maps and whose lock
// (if any) nobody holds. Returns the files removed.
std::vector<std::string> remove_unused_domain_ports(int domain_id, const std::string& shm_dir = "/dev/shm");

// Fast DDS data-sharing files (fast_datasharing_<guid>: a writer's pool of
// frames, a reader's notifications) are removed by their endpoint when it is
// deleted, and left behind when its process is killed. They carry no domain,
// so this removes those that no live process maps and that are older than
// `min_age_s` (a writer maps its file as it creates it). Returns the files removed.
std::vector<std::string> remove_unused_datasharing_files(const std::string& shm_dir = "/dev/shm", double min_age_s = 10.0);

}  // namespace daf::launch
