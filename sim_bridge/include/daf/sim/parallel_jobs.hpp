#pragma once
// The parallel, resumable generators' loop (sounds, frames): items shared
// out over threads, a progress report while they run, the first failure
// rethrown.
#include <cstddef>
#include <functional>

namespace daf::sim {

// Runs items 0..n-1 on max(1, jobs) threads. Each thread calls make_worker()
// once for its own item function (so it can hold per-thread state, such as
// an HRTF handle) and calls it for every item it takes. `report`, if set,
// runs every 200 ms and once at the end. The first exception stops the
// threads taking items and is rethrown here after they have all finished.
void run_parallel(std::size_t n, int jobs, const std::function<std::function<void(std::size_t)>()>& make_worker,
                  const std::function<void()>& report);

}  // namespace daf::sim
