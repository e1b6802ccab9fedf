#include "daf/sim/worker_pool.hpp"

#include <stdexcept>
#include <string>

namespace daf::sim {

WorkerPool::WorkerPool(int threads) {
  if (threads < 1) throw std::invalid_argument("worker pool: threads must be at least 1, got " + std::to_string(threads));
  for (int k = 1; k < threads; ++k) helpers_.emplace_back([this] { helper_loop(); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (auto& t : helpers_) t.join();
}

void WorkerPool::run(std::size_t n, const std::function<void(std::size_t)>& task) {
  if (n == 0) return;
  if (helpers_.empty() || n == 1) {  // nothing to share: no wake-up at all
    for (std::size_t i = 0; i < n; ++i) task(i);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    task_ = &task;
    count_ = pending_ = n;
    next_ = 0;
    failure_ = nullptr;
    ++generation_;
  }
  wake_.notify_all();
  work_on_current();
  std::exception_ptr failure;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    // Helpers that woke for this run may still be leaving work_on_current.
    finished_.wait(lock, [this] { return pending_ == 0 && busy_helpers_ == 0; });
    task_ = nullptr;
    failure = failure_;
    failure_ = nullptr;
  }
  if (failure) std::rethrow_exception(failure);
}

void WorkerPool::work_on_current() {
  for (;;) {
    std::size_t i = 0;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (next_ >= count_) return;
      i = next_++;
    }
    try {
      (*task_)(i);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!failure_) failure_ = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(mutex_);
    if (--pending_ == 0) finished_.notify_all();
  }
}

void WorkerPool::helper_loop() {
  std::size_t seen = 0;
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || generation_ != seen; });
      if (stopping_) return;
      seen = generation_;
      ++busy_helpers_;
    }
    work_on_current();
    std::lock_guard<std::mutex> lock(mutex_);
    if (--busy_helpers_ == 0 && pending_ == 0) finished_.notify_all();
  }
}

}  // namespace daf::sim
