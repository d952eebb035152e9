#include "core/parallel.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace lagr::core {

int ResolveThreads(int threads) {
  if (threads > 0) return threads;
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

int WorkerCount(int64_t n, int threads) {
  return static_cast<int>(std::max<int64_t>(1, std::min<int64_t>(ResolveThreads(threads), n)));
}

void ParallelFor(int64_t n, int threads, const std::function<void(int64_t, int)>& fn) {
  if (n <= 0) return;
  const int t = WorkerCount(n, threads);
  if (t <= 1) {
    for (int64_t i = 0; i < n; ++i) fn(i, 0);
    return;
  }
  std::atomic<int64_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex mu;
  int64_t err_index = n;
  std::exception_ptr err;
  auto work = [&](int worker) {
    for (;;) {
      if (failed.load()) return;
      const int64_t i = next.fetch_add(1);
      if (i >= n) return;
      try {
        fn(i, worker);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (i < err_index) err_index = i, err = std::current_exception();
        failed = true;
      }
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(t - 1);
  for (int i = 1; i < t; ++i) pool.emplace_back(work, i);
  work(0);
  for (auto& th : pool) th.join();
  if (err) std::rethrow_exception(err);
}

WorkerPool::WorkerPool(int workers)
    : workers_(std::max(1, workers)), sync_(std::max(1, workers)), errors_(workers_) {
  for (int w = 1; w < workers_; ++w) threads_.emplace_back([this, w] { Loop(w); });
}

WorkerPool::~WorkerPool() {
  if (threads_.empty()) return;
  stop_ = true;
  sync_.arrive_and_wait();
  for (auto& t : threads_) t.join();
}

void WorkerPool::Share(int w) {
  try {
    for (size_t i = w; i < count_; i += workers_) (*fn_)(i);
  } catch (...) {
    errors_[w] = std::current_exception();
  }
}

void WorkerPool::Loop(int w) {
  for (;;) {
    sync_.arrive_and_wait();  // a loop is ready (or the pool stops)
    if (stop_) return;
    Share(w);
    sync_.arrive_and_wait();  // the loop is done
  }
}

void WorkerPool::Run(size_t count, const std::function<void(size_t)>& fn) {
  fn_ = &fn;
  count_ = count;
  std::fill(errors_.begin(), errors_.end(), nullptr);
  if (!threads_.empty()) sync_.arrive_and_wait();
  Share(0);
  if (!threads_.empty()) sync_.arrive_and_wait();
  fn_ = nullptr;
  for (auto& e : errors_)
    if (e) std::rethrow_exception(e);
}

}  // namespace lagr::core
