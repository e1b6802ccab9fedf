#include "daf/sim/parallel_jobs.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace daf::sim {

void run_parallel(std::size_t n, int jobs, const std::function<std::function<void(std::size_t)>()>& make_worker,
                  const std::function<void()>& report) {
  std::atomic<std::size_t> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto thread_body = [&] {
    try {
      const auto work = make_worker();
      for (std::size_t i; (i = next++) < n;) work(i);
    } catch (...) {
      std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      next = n;
    }
  };
  std::vector<std::thread> threads;
  for (int j = 0; j < std::max(1, jobs); ++j) threads.emplace_back(thread_body);
  std::atomic<bool> finished{false};
  std::thread reporter;
  if (report)
    reporter = std::thread([&] {
      while (!finished) {
        report();
        std::this_thread::sleep_for(std::chrono::milliseconds(200));
      }
    });
  for (auto& t : threads) t.join();
  finished = true;
  if (reporter.joinable()) reporter.join();
  if (report) report();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace daf::sim
