#pragma once
// A fixed set of worker threads with a bounded task queue, for the independent runs of
// crv, tune and compare: at most `workers` tasks run at once, submit() blocks while the
// queue is full, and a task's exception reaches the caller through its future. The pool is
// an object the caller owns (no process-wide pool); a task must not submit to its own pool.

#include <algorithm>
#include <condition_variable>
#include <cstddef>
#include <future>
#include <memory>
#include <mutex>
#include <queue>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

namespace steercal {

/// std::thread::hardware_concurrency(), at least 1.
std::size_t hardwareWorkerCount();

class WorkerPool {
 public:
  /// `workers` threads (at least 1); a queue of `queue_capacity` waiting tasks (0: twice the
  /// workers).
  explicit WorkerPool(std::size_t workers = hardwareWorkerCount(), std::size_t queue_capacity = 0);
  /// Runs the tasks still queued, then joins the threads.
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  std::size_t workers() const { return threads_.size(); }

  /// Queues task() (blocking while the queue is full); the future holds its result or its
  /// exception.
  template <class F>
  std::future<std::invoke_result_t<F&>> submit(F task) {
    std::packaged_task<std::invoke_result_t<F&>()> packaged(std::move(task));
    std::future<std::invoke_result_t<F&>> future = packaged.get_future();
    push(std::make_unique<Job<decltype(packaged)>>(std::move(packaged)));
    return future;
  }

 private:
  struct JobBase {
    virtual ~JobBase() = default;
    virtual void run() = 0;
  };
  template <class Packaged>
  struct Job final : JobBase {
    explicit Job(Packaged p) : packaged(std::move(p)) {}
    void run() override { packaged(); }
    Packaged packaged;
  };

  void push(std::unique_ptr<JobBase> job);
  void work();

  std::size_t capacity_;
  std::mutex mutex_;
  std::condition_variable not_empty_, not_full_;
  std::queue<std::unique_ptr<JobBase>> queue_;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

/// task(0) … task(count − 1) on a pool of min(count, workers) threads. When it returns every
/// task has finished, so tasks may refer to the caller's locals; the futures are ready, in
/// index order, each holding its task's result or exception.
template <class F>
auto runTasks(std::size_t count, F task, std::size_t workers = hardwareWorkerCount())
    -> std::vector<std::future<std::invoke_result_t<F&, std::size_t>>> {
  std::vector<std::future<std::invoke_result_t<F&, std::size_t>>> futures;
  futures.reserve(count);
  {
    WorkerPool pool(std::max<std::size_t>(1, std::min(count, workers)));
    for (std::size_t k = 0; k < count; ++k)
      futures.push_back(pool.submit([&task, k] { return task(k); }));
  }  // the pool's destructor waits for every task
  return futures;
}

/// runTasks(), then the results in index order; the first failed task's exception (in index
/// order) is rethrown, after every task has finished.
template <class F>
auto parallelMap(std::size_t count, F task, std::size_t workers = hardwareWorkerCount())
    -> std::vector<std::invoke_result_t<F&, std::size_t>> {
  std::vector<std::invoke_result_t<F&, std::size_t>> results;
  results.reserve(count);
  for (auto& future : runTasks(count, std::move(task), workers)) results.push_back(future.get());
  return results;
}

/// parallelMap() for tasks without a result.
template <class F>
void parallelFor(std::size_t count, F task, std::size_t workers = hardwareWorkerCount()) {
  for (auto& future : runTasks(count, std::move(task), workers)) future.get();
}

}  // namespace steercal
