// The worker pool: every worker runs each call's task once, the caller as worker 0, whether the
// workers were spinning or asleep when the call came; a worker's exception comes back once all
// have finished.

#include "parallel/worker_pool.hpp"

#include <array>
#include <atomic>
#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>

#include <gtest/gtest.h>

namespace imd {
namespace {

TEST(WorkerPool, EveryWorkerRunsEachCallOnceTheCallerAsWorkerZero) {
  WorkerPool pool(4);
  ASSERT_EQ(pool.size(), 4u);
  const std::thread::id caller = std::this_thread::get_id();
  std::array<std::atomic<int>, 4> runs{};
  std::atomic<int> others_on_caller{0}, zero_elsewhere{0};
  for (int call = 0; call < 300; ++call) {
    // Calls back to back (the workers still spinning) and after a pause longer than the spin
    // (asleep).
    if (call % 50 == 49) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    pool.run([&](unsigned k) {
      runs[k].fetch_add(1);
      if (k == 0 && std::this_thread::get_id() != caller) zero_elsewhere.fetch_add(1);
      if (k != 0 && std::this_thread::get_id() == caller) others_on_caller.fetch_add(1);
    });
    // Each call returns only when all have run: the counts agree after every call.
    for (const auto& r : runs) ASSERT_EQ(r.load(), call + 1) << "call " << call;
  }
  EXPECT_EQ(zero_elsewhere.load(), 0);
  EXPECT_EQ(others_on_caller.load(), 0);
}

TEST(WorkerPool, TheLowestNumberedWorkersExceptionComesBackOnceAllHaveFinished) {
  WorkerPool pool(4);
  std::atomic<bool> slow_done{false};
  try {
    pool.run([&](unsigned k) {
      if (k == 1) {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
        throw std::runtime_error("worker 1");
      }
      if (k == 2) throw std::runtime_error("worker 2");
      if (k == 3) {
        std::this_thread::sleep_for(std::chrono::milliseconds(30));
        slow_done = true;
      }
    });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "worker 1");
  }
  EXPECT_TRUE(slow_done) << "run returned before every worker had finished";
  // The pool goes on after a failed call, and forgets its errors.
  std::atomic<int> ran{0};
  EXPECT_NO_THROW(pool.run([&](unsigned) { ran.fetch_add(1); }));
  EXPECT_EQ(ran.load(), 4);
}

TEST(WorkerPool, OneWorkerIsTheCallerAndNoneIsRefused) {
  WorkerPool one(1);
  const std::thread::id caller = std::this_thread::get_id();
  bool on_caller = false;
  one.run([&](unsigned k) { on_caller = k == 0 && std::this_thread::get_id() == caller; });
  EXPECT_TRUE(on_caller);
  EXPECT_THROW(WorkerPool(0), std::invalid_argument);
}

}  // namespace
}  // namespace imd
