#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <future>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "steercal/common/worker_pool.hpp"

namespace steercal {
namespace {

using namespace std::chrono_literals;

/// Waits (up to a generous time) for `done` to hold; false on time-out.
template <class Predicate>
bool waitFor(Predicate done) {
  const auto until = std::chrono::steady_clock::now() + 10s;
  while (!done()) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::yield();
  }
  return true;
}

TEST(WorkerPool, SizedToTheCoresAndAtLeastOne) {
  EXPECT_GE(hardwareWorkerCount(), 1u);
  EXPECT_EQ(WorkerPool().workers(), hardwareWorkerCount());
  EXPECT_EQ(WorkerPool(0).workers(), 1u);
  EXPECT_EQ(WorkerPool(3).workers(), 3u);
}

// Every task holds until `workers` tasks run together (or a time-out): the largest number
// running at once is then exactly the pool's size, never more.
TEST(WorkerPool, NeverRunsMoreTasksThanWorkers) {
  constexpr std::size_t kWorkers = 3;
  std::atomic<int> running{0}, most{0};
  parallelFor(
      24,
      [&](std::size_t) {
        const int now = ++running;
        int seen = most.load();
        while (now > seen && !most.compare_exchange_weak(seen, now)) {
        }
        waitFor([&] { return most.load() >= static_cast<int>(kWorkers); });
        std::this_thread::sleep_for(1ms);
        --running;
      },
      kWorkers);
  EXPECT_EQ(most.load(), static_cast<int>(kWorkers));
  EXPECT_EQ(running.load(), 0);
}

TEST(WorkerPool, SubmitBlocksWhileTheQueueIsFull) {
  std::promise<void> gate;
  std::shared_future<void> open = gate.get_future().share();
  WorkerPool pool(1, 2);
  std::vector<std::future<void>> futures;
  std::atomic<int> started{0};
  futures.push_back(pool.submit([&] {
    ++started;
    open.wait();
  }));
  ASSERT_TRUE(waitFor([&] { return started.load() == 1; }));  // the worker is busy
  for (int k = 0; k < 2; ++k) futures.push_back(pool.submit([&] { open.wait(); }));  // queue full
  std::atomic<bool> submitted{false};
  std::thread late([&] {
    futures.push_back(pool.submit([] {}));
    submitted = true;
  });
  std::this_thread::sleep_for(100ms);
  EXPECT_FALSE(submitted.load());
  gate.set_value();
  late.join();
  EXPECT_TRUE(submitted.load());
  for (auto& f : futures) f.get();
}

TEST(WorkerPool, ResultsInIndexOrder) {
  const std::vector<std::size_t> squares = parallelMap(
      64,
      [](std::size_t k) {
        std::this_thread::sleep_for(
            std::chrono::microseconds(50 * ((k * 7) % 5)));  // finish out of order
        return k * k;
      },
      4);
  ASSERT_EQ(squares.size(), 64u);
  for (std::size_t k = 0; k < squares.size(); ++k) EXPECT_EQ(squares[k], k * k);
}

// The first failure in index order reaches the caller, once every task has finished (tasks
// refer to the caller's locals).
TEST(WorkerPool, ExceptionsReachTheCallerAfterEveryTaskFinished) {
  std::atomic<int> finished{0};
  try {
    parallelMap(
        16,
        [&](std::size_t k) {
          std::this_thread::sleep_for(1ms);
          ++finished;
          if (k == 5 || k == 11) throw std::runtime_error("task " + std::to_string(k) + " failed");
          return static_cast<int>(k);
        },
        3);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "task 5 failed");
  }
  EXPECT_EQ(finished.load(), 16);

  // runTasks keeps each task's outcome: the others' results, and each failure in its future.
  auto futures = runTasks(
      4,
      [](std::size_t k) {
        if (k == 2) throw std::invalid_argument("two");
        return k;
      },
      2);
  EXPECT_EQ(futures[0].get(), 0u);
  EXPECT_EQ(futures[1].get(), 1u);
  EXPECT_THROW(futures[2].get(), std::invalid_argument);
  EXPECT_EQ(futures[3].get(), 3u);
}

}  // namespace
}  // namespace steercal
