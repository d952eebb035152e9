#pragma once
// The one thread pool: ParallelFor over task indices with a deterministic outcome. Tasks are
// claimed in index order by up to `threads` workers; each task must write only its own results
// (indexed by task), so the result never depends on the thread count or the interleaving.
#include <cstdint>
#include <functional>

namespace lagr::core {

/// `threads` > 0 as given; otherwise std::thread::hardware_concurrency() (at least 1).
int ResolveThreads(int threads);

/// Runs fn(task, worker) for task = 0..n-1 on min(ResolveThreads(threads), n) workers, worker
/// in [0, workers): the calling thread is worker 0. After a failure no new task starts; the
/// exception of the lowest failing task is rethrown (the one a sequential run would throw).
void ParallelFor(int64_t n, int threads, const std::function<void(int64_t task, int worker)>& fn);

/// The number of workers ParallelFor(n, threads, ...) uses.
int WorkerCount(int64_t n, int threads);

}  // namespace lagr::core
