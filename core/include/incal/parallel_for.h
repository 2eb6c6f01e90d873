// Running independent tasks on a few threads (compare's fits, batch's
// datasets): each index once, the caller's thread among the workers.
#ifndef INCAL_PARALLEL_FOR_H_
#define INCAL_PARALLEL_FOR_H_

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <functional>
#include <thread>
#include <vector>

namespace incal {

// The number of threads ParallelFor(jobs, count, ...) uses.
inline int ParallelThreads(int jobs, size_t count) {
  return std::max(1, std::min<int>(jobs, static_cast<int>(std::min<size_t>(count, 1 << 20))));
}

// Calls body(index, worker) for every index in [0, count) on
// ParallelThreads(jobs, count) threads; `worker` (0 .. threads-1) lets a task
// use per-thread state. Results go into slots by index, so they do not depend
// on the number of threads. body must not throw.

inline void ParallelFor(int jobs, size_t count, const std::function<void(size_t index, int worker)>& body) {
  const int threads = ParallelThreads(jobs, count);
  std::atomic<size_t> next{0};
  auto run = [&](int worker) {
    for (size_t i; (i = next.fetch_add(1)) < count;) body(i, worker);
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(run, t);
  run(0);
  for (auto& t : pool) t.join();
}

}  // namespace incal

#endif  // INCAL_PARALLEL_FOR_H_
