#include "incal/deferred_sync.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>

#include "fault_injection.h"
#include "incal/errors.h"

namespace incal {

DeferredSync::DeferredSync(const std::string& dir) : dir_(dir) {
  fd_ = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd_ < 0) throw OutputError(dir + ": cannot open the output folder to sync it: " + std::strerror(errno));
  thread_ = std::thread([this] { Run(); });
}

DeferredSync::~DeferredSync() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_one();
  if (thread_.joinable()) thread_.join();
  if (fd_ >= 0) ::close(fd_);
}

void DeferredSync::Written() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (written_) return;
    written_ = true;
  }
  wake_.notify_one();
}

void DeferredSync::Run() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [this] { return written_ || stop_; });
    if (stop_) return;
    written_ = false;
    lock.unlock();
    const bool ok = ::syncfs(fd_) == 0;
    lock.lock();
    // Kept for Finish: this descriptor has been told of the error, and the
    // final syncfs on it would not be told again.
    if (!ok) failed_ = true;
    if (wake_.wait_for(lock, std::chrono::milliseconds(kIntervalMs), [this] { return stop_; })) return;
  }
}

void DeferredSync::Finish() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_one();
  if (thread_.joinable()) thread_.join();
  const bool failed = internal::InjectFault("fsync") || ::syncfs(fd_) != 0;
  const int e = errno;
  if (failed || failed_) throw OutputError(dir_ + ": cannot sync the outputs to disk" + (failed ? std::string(": ") + std::strerror(e) : ""));
}

}  // namespace incal
