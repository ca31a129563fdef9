#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

#include "worker_pool.h"

namespace lw {
namespace {

TEST(WorkerPool, EveryIndexRunsOnceInEveryJob) {
  WorkerPool pool(3);
  ASSERT_EQ(pool.threads(), 3);
  for (int job = 0; job < 200; ++job) {
    std::vector<std::atomic<int>> calls(3);
    pool.run([&](int i) { calls[std::size_t(i)]++; });
    for (int i = 0; i < 3; ++i) EXPECT_EQ(calls[std::size_t(i)].load(), 1) << "job " << job << ", index " << i;
  }
}

TEST(WorkerPool, IndexZeroRunsOnTheCallerAndTheOthersDoNot) {
  WorkerPool pool(2);
  std::thread::id ids[2];
  pool.run([&](int i) { ids[i] = std::this_thread::get_id(); });
  EXPECT_EQ(ids[0], std::this_thread::get_id());
  EXPECT_NE(ids[1], std::this_thread::get_id());
}

TEST(WorkerPool, OneThreadRunsInline) {
  WorkerPool pool(1);
  EXPECT_EQ(pool.threads(), 1);
  int calls = 0;
  pool.run([&](int i) {
    EXPECT_EQ(i, 0);
    ++calls;
  });
  EXPECT_EQ(calls, 1);
}

TEST(WorkerPool, AWorkersExceptionReachesTheCallerAndThePoolGoesOn) {
  WorkerPool pool(2);
  EXPECT_THROW(pool.run([](int i) {
    if (i == 1) throw std::runtime_error("worker failed");
  }),
               std::runtime_error);
  std::atomic<int> calls = 0;
  pool.run([&](int) { calls++; });
  EXPECT_EQ(calls.load(), 2);
}

TEST(WorkerPool, TheResultsOfAllIndicesAreVisibleAfterRun) {
  WorkerPool pool(2);
  std::vector<long> sums(2, 0);
  for (int job = 1; job <= 50; ++job) {
    pool.run([&](int i) {
      long s = 0;
      for (int k = 0; k < 10000; ++k) s += k % (job + i);
      sums[std::size_t(i)] = s;
    });
    long expect1 = 0;
    for (int k = 0; k < 10000; ++k) expect1 += k % (job + 1);
    ASSERT_EQ(sums[1], expect1);
  }
}

}  // namespace
}  // namespace lw
