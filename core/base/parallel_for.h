// Running independent tasks on a few threads (compare's fits, batch's
// datasets, chunks of stations): each index once, the caller's thread among
// the workers, the others from the worker pool when it is free.
#ifndef INCAL_PARALLEL_FOR_H_
#define INCAL_PARALLEL_FOR_H_

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include "base/worker_pool.h"

namespace incal {

// The number of threads ParallelFor(jobs, count, ...) uses.
inline int ParallelThreads(int jobs, size_t count) {
  return std::max(1, std::min<int>(jobs, static_cast<int>(std::min<size_t>(count, 1 << 20))));
}

// Calls body(index, worker) for every index in [0, count) on
// ParallelThreads(jobs, count) threads; `worker` (0 .. threads-1) lets a task
// use per-thread state. Results go into slots by index, so they do not depend
// on the number of threads. The first exception a body throws stops the
// indices not yet started and is rethrown here once every thread is done.
inline void ParallelFor(int jobs, size_t count, const std::function<void(size_t index, int worker)>& body) {
  const int threads = ParallelThreads(jobs, count);
  std::atomic<size_t> next{0};
  std::mutex mutex;
  std::exception_ptr error;
  auto guarded = [&](size_t i, int worker) {
    try {
      body(i, worker);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!error) error = std::current_exception();
      next = count;
    }
  };
  // Indices are handed out here too, so that an error stops the rest.
  auto run = [&](int worker) {
    for (size_t i; (i = next.fetch_add(1)) < count;) guarded(i, worker);
  };
  if (threads <= 1) {
    run(0);
  } else if (!RunOnWorkerPool(threads, static_cast<size_t>(threads), [&](size_t, int worker) { run(worker); })) {
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back(run, t);
    run(0);
    for (auto& t : pool) t.join();
  }
  if (error) std::rethrow_exception(error);
}

// The number of chunks of `chunk` items that cover n items.
inline size_t ChunkCount(size_t n, size_t chunk) { return n == 0 ? 0 : (n - 1) / chunk + 1; }

// fn(c, first, last) for the c-th chunk [first, last) of [0, n), chunks of
// `chunk` items, on ParallelFor(jobs, ...) threads. The chunks do not depend
// on the number of threads: sums taken per chunk and then over the chunks in
// order are the same on any number.
inline void ParallelForChunks(int jobs, size_t n, size_t chunk,
                              const std::function<void(size_t c, size_t first, size_t last)>& fn) {
  ParallelFor(jobs, ChunkCount(n, chunk),
              [&](size_t c, int) { fn(c, c * chunk, std::min(n, (c + 1) * chunk)); });
}

}  // namespace incal

#endif  // INCAL_PARALLEL_FOR_H_
