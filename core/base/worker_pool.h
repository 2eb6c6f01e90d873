// A process-wide pool of helper threads for short parallel sections (the
// normal equations of each solver iteration, the per-station checks and
// evaluations of a fit). Threads started per section cost little, but on a
// virtual machine an idle core takes milliseconds to wake, as long as a
// section of a large fit lasts: the helpers wait a little while busy
// (yielding to any other thread) before they sleep, so that back-to-back
// sections find them awake.
#ifndef INCAL_WORKER_POOL_H_
#define INCAL_WORKER_POOL_H_

#include <cstddef>
#include <functional>

namespace incal {

// Calls body(index, worker) for every index in [0, count) on the calling
// thread (worker 0) and up to threads - 1 pooled helpers (workers 1, 2, ...),
// and returns when all are done. body must not throw. Returns false, having
// run nothing, when the pool is already running a section (a concurrent or
// nested call): the caller then uses threads of its own.
bool RunOnWorkerPool(int threads, size_t count, const std::function<void(size_t index, int worker)>& body);

}  // namespace incal

#endif  // INCAL_WORKER_POOL_H_
