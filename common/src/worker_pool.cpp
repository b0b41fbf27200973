#include "steercal/common/worker_pool.hpp"

namespace steercal {

std::size_t hardwareWorkerCount() {
  return std::max(1u, std::thread::hardware_concurrency());
}

WorkerPool::WorkerPool(std::size_t workers, std::size_t queue_capacity)
    : capacity_(queue_capacity > 0 ? queue_capacity : 2 * std::max<std::size_t>(1, workers)) {
  const std::size_t count = std::max<std::size_t>(1, workers);
  threads_.reserve(count);
  for (std::size_t k = 0; k < count; ++k) threads_.emplace_back([this] { work(); });
}

WorkerPool::~WorkerPool() {
  {
    const std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  not_empty_.notify_all();
  for (std::thread& thread : threads_) thread.join();
}

void WorkerPool::push(std::unique_ptr<JobBase> job) {
  std::unique_lock lock(mutex_);
  not_full_.wait(lock, [this] { return queue_.size() < capacity_; });
  queue_.push(std::move(job));
  lock.unlock();
  not_empty_.notify_one();
}

void WorkerPool::work() {
  for (;;) {
    std::unique_lock lock(mutex_);
    not_empty_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
    if (queue_.empty()) return;  // stopping, and nothing left to run
    std::unique_ptr<JobBase> job = std::move(queue_.front());
    queue_.pop();
    lock.unlock();
    not_full_.notify_one();
    job->run();  // a packaged task: its exception goes to its future
  }
}

}  // namespace steercal
