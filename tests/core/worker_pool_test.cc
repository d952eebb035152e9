// core::WorkerPool: workers kept across many short loops, each worker a fixed share of indices.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "core/parallel.h"

namespace lagr::core {
namespace {

TEST(WorkerPool, EveryIndexOnceOnItsWorkerAcrossManyRuns) {
  for (int workers : {1, 2, 3, 5}) {
    WorkerPool pool(workers);
    EXPECT_EQ(pool.Workers(), workers);
    for (size_t count : {size_t{0}, size_t{1}, size_t{4}, size_t{97}}) {
      std::vector<int> hits(count, 0);
      std::vector<std::thread::id> who(count);
      pool.Run(count, [&](size_t i) {
        ++hits[i];
        who[i] = std::this_thread::get_id();
      });
      for (size_t i = 0; i < count; ++i) {
        EXPECT_EQ(hits[i], 1) << "workers " << workers << " index " << i;
        // A fixed share: indices w apart from one another run on the same thread.
        if (i >= static_cast<size_t>(workers)) {
          EXPECT_EQ(who[i], who[i - workers]);
        }
      }
      if (count > 0) {
        EXPECT_EQ(who[0], std::this_thread::get_id());  // the caller is worker 0
      }
    }
  }
}

TEST(WorkerPool, RethrowsTheLowestFailingWorkerAndStaysUsable) {
  WorkerPool pool(3);
  try {
    pool.Run(30, [](size_t i) {
      if (i == 7 || i == 5) throw std::runtime_error("task " + std::to_string(i));
    });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    // 7 runs on worker 1 and 5 on worker 2: worker 1's is rethrown.
    EXPECT_STREQ(e.what(), "task 7");
  }
  std::vector<int> hits(10, 0);
  pool.Run(hits.size(), [&](size_t i) { ++hits[i]; });  // an earlier error is not rethrown again
  for (int h : hits) EXPECT_EQ(h, 1);
}

TEST(WorkerPool, AtLeastOneWorker) {
  WorkerPool pool(0);
  EXPECT_EQ(pool.Workers(), 1);
  int n = 0;
  pool.Run(3, [&](size_t) { ++n; });
  EXPECT_EQ(n, 3);
}

}  // namespace
}  // namespace lagr::core
