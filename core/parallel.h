#pragma once
// The one thread pool: ParallelFor over task indices with a deterministic outcome. Tasks are
// claimed in index order by up to `threads` workers; each task must write only its own results
// (indexed by task), so the result never depends on the thread count or the interleaving.
#include <barrier>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <thread>
#include <vector>

namespace lagr::core {

/// `threads` > 0 as given; otherwise std::thread::hardware_concurrency() (at least 1).
int ResolveThreads(int threads);

/// Runs fn(task, worker) for task = 0..n-1 on min(ResolveThreads(threads), n) workers, worker
/// in [0, workers): the calling thread is worker 0. After a failure no new task starts; the
/// exception of the lowest failing task is rethrown (the one a sequential run would throw).
void ParallelFor(int64_t n, int threads, const std::function<void(int64_t task, int worker)>& fn);

/// The number of workers ParallelFor(n, threads, ...) uses.
int WorkerCount(int64_t n, int threads);

/// Workers kept across many short parallel loops (ParallelFor starts its threads per call, which
/// costs more than a loop of a few hundred microseconds). Run(count, fn) calls fn(i) for every
/// i < count, worker w taking the fixed share i = w, w + Workers(), ...; the calling thread is
/// worker 0 and Run returns when every share is done. Results must be written per index, so
/// they do not depend on the worker count. A worker stops its share at its first exception; Run
/// rethrows the exception of the lowest-numbered failing worker. Not reentrant; one caller.
class WorkerPool {
 public:
  /// `workers` >= 1 (1: Run is a plain loop on the calling thread).
  explicit WorkerPool(int workers);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;
  int Workers() const { return workers_; }
  void Run(size_t count, const std::function<void(size_t)>& fn);

 private:
  void Share(int w);
  void Loop(int w);
  int workers_;
  const std::function<void(size_t)>* fn_ = nullptr;
  size_t count_ = 0;
  bool stop_ = false;
  std::barrier<> sync_;
  std::vector<std::exception_ptr> errors_;
  std::vector<std::thread> threads_;
};

}  // namespace lagr::core
