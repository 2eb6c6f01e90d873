#include "io/signalled_worker.h"

#include <utility>

namespace incal {
namespace internal {

SignalledWorker::SignalledWorker(std::function<void()> work, std::chrono::milliseconds rest)
    : work_(std::move(work)), rest_(rest), thread_([this] { Run(); }) {}

void SignalledWorker::Signal() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (signalled_) return;
    signalled_ = true;
  }
  wake_.notify_one();
}

void SignalledWorker::Stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_one();
  if (thread_.joinable()) thread_.join();
}

void SignalledWorker::Run() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [this] { return signalled_ || stop_; });
    if (stop_) return;
    signalled_ = false;
    lock.unlock();
    work_();
    lock.lock();
    if (rest_.count() > 0 && wake_.wait_for(lock, rest_, [this] { return stop_; })) return;
  }
}

}  // namespace internal
}  // namespace incal
