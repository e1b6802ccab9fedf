#pragma once
// A persistent pool of threads for the simulator's data-parallel loops (the
// bands of a render, the episodes of a vector environment): started once and
// reused, so a loop costs a wake-up rather than a thread's creation.
//
// run(n, task) calls task(0) .. task(n - 1), each exactly once, on the
// caller's thread and the pool's, and returns when all are done. Which
// thread runs which index is not fixed, so a task must depend on its index
// alone: then the results do not depend on the thread count. The first
// exception a task throws is rethrown by run() after every task has ended.
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace daf::sim {

class WorkerPool {
 public:
  // `threads` counts the caller: threads - 1 helpers are started. Throws
  // std::invalid_argument for threads < 1.
  explicit WorkerPool(int threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int threads() const { return static_cast<int>(helpers_.size()) + 1; }
  // Not reentrant: one run at a time per pool (a task must not call run).
  void run(std::size_t n, const std::function<void(std::size_t)>& task);

 private:
  void helper_loop();
  void work_on_current();

  std::vector<std::thread> helpers_;
  std::mutex mutex_;
  std::condition_variable wake_, finished_;
  const std::function<void(std::size_t)>* task_ = nullptr;
  std::size_t count_ = 0, next_ = 0, pending_ = 0;
  std::size_t generation_ = 0;
  int busy_helpers_ = 0;
  bool stopping_ = false;
  std::exception_ptr failure_;
};

}  // namespace daf::sim
