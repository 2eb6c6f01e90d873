// Starting a file's write-back early (internal header of output_set.cc).
#ifndef INCAL_CORE_SRC_WRITEBACK_STARTER_H_
#define INCAL_CORE_SRC_WRITEBACK_STARTER_H_

#include <fcntl.h>

#include <condition_variable>
#include <cstddef>
#include <mutex>
#include <thread>

namespace incal {
namespace internal {

// Starts the write-back of a large file's bytes as they are written, on a
// thread of its own: sync_file_range may wait for the disk's queue (3-6 ms a
// call was seen), and the thread writing the file must not, or the threads
// formatting it stall behind it. Stopped (joined) before the fsync.
class WritebackStarter {
 public:
  explicit WritebackStarter(int fd) : fd_(fd) {}
  ~WritebackStarter() { Stop(); }
  void Upto(size_t bytes) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      target_ = bytes;
      if (!thread_.joinable()) thread_ = std::thread([this] { Run(); });
    }
    wake_.notify_one();
  }
  void Stop() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_one();
    if (thread_.joinable()) thread_.join();
  }

 private:
  void Run() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      wake_.wait(lock, [this] { return stop_ || target_ > started_; });
      if (stop_) return;
      const size_t from = started_, to = target_;
      started_ = to;
      lock.unlock();
      ::sync_file_range(fd_, static_cast<off_t>(from), static_cast<off_t>(to - from),
                        SYNC_FILE_RANGE_WRITE);  // advisory: a failure shows at the fsync
      lock.lock();
    }
  }

  const int fd_;
  std::mutex mutex_;
  std::condition_variable wake_;
  size_t target_ = 0, started_ = 0;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace internal
}  // namespace incal

#endif  // INCAL_CORE_SRC_WRITEBACK_STARTER_H_
