#include "base/worker_pool.h"

#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

namespace incal {
namespace {

// How long a helper keeps looking for the next section before it sleeps:
// longer than the gaps between the sections of one fit, short enough that
// an idle process stops using the core at once.
constexpr auto kAwake = std::chrono::milliseconds(1);

class WorkerPool {
 public:
  static WorkerPool& Get() {
    static WorkerPool* pool = [] {
      // A child forked from a process with helpers has none of them, and
      // may have copies of locks they held: it runs without the pool.
      pthread_atfork(nullptr, nullptr, [] { forked_child_ = true; });
      return new WorkerPool;  // never destroyed: helpers may outlive static destructors
    }();
    return *pool;
  }

  bool Run(int threads, size_t count, const std::function<void(size_t, int)>& body) {
    if (forked_child_) return false;
    std::unique_lock<std::mutex> busy(busy_, std::try_to_lock);
    if (!busy.owns_lock()) return false;
    Grow(threads - 1);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      body_ = &body;
      count_ = count;
      next_ = 0;
      helpers_wanted_ = threads - 1;
      helpers_joined_ = 0;
      open_ = true;
      generation_.fetch_add(1);
    }
    wake_.notify_all();
    Work(0);
    // Closed: a helper that wakes late finds nothing to join, and this
    // returns once those that joined have left the body.
    std::unique_lock<std::mutex> lock(mutex_);
    open_ = false;
    left_.wait(lock, [this] { return running_ == 0; });
    body_ = nullptr;
    return true;
  }

 private:
  // Called before the section's generation is published: a new helper
  // starts from the one before it, so it joins this section too.
  void Grow(int helpers) {
    while (static_cast<int>(helpers_.size()) < helpers) {
      helpers_.emplace_back([this, seen = generation_.load()] { Loop(seen); });
      helpers_.back().detach();
    }
  }

  void Work(int worker) {
    for (size_t i; (i = next_.fetch_add(1)) < count_;) (*body_)(i, worker);
  }

  void Loop(uint64_t seen) {
    for (;;) {
      const auto start = std::chrono::steady_clock::now();
      while (generation_.load() == seen && std::chrono::steady_clock::now() - start < kAwake) sched_yield();
      int worker = 0;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [&] { return generation_.load() != seen; });
        seen = generation_.load();
        if (!open_ || helpers_joined_ >= helpers_wanted_) continue;
        worker = ++helpers_joined_;
        ++running_;
      }
      Work(worker);
      std::lock_guard<std::mutex> lock(mutex_);
      if (--running_ == 0) left_.notify_all();
    }
  }

  static inline std::atomic<bool> forked_child_{false};
  std::mutex busy_;   // held by the one section running
  std::mutex mutex_;  // guards the section's state below
  std::condition_variable wake_, left_;
  std::atomic<uint64_t> generation_{0};
  const std::function<void(size_t, int)>* body_ = nullptr;
  size_t count_ = 0;
  std::atomic<size_t> next_{0};
  int helpers_wanted_ = 0, helpers_joined_ = 0, running_ = 0;
  bool open_ = false;
  std::vector<std::thread> helpers_;
};

}  // namespace

bool RunOnWorkerPool(int threads, size_t count, const std::function<void(size_t, int)>& body) {
  return WorkerPool::Get().Run(threads, count, body);
}

}  // namespace incal
