// Starting a file's write-back early (internal header of output_set.cc).
#ifndef INCAL_CORE_SRC_WRITEBACK_STARTER_H_
#define INCAL_CORE_SRC_WRITEBACK_STARTER_H_

#include <fcntl.h>

#include <atomic>
#include <cstddef>
#include <memory>

#include "io/signalled_worker.h"

namespace incal {
namespace internal {

// Starts the write-back of a large file's bytes as they are written, on a
// thread of its own (made at the first call): sync_file_range may wait for
// the disk's queue (3-6 ms a call was seen), and the thread writing the file
// must not, or the threads formatting it stall behind it. Stopped (joined)
// before the fsync.
class WritebackStarter {
 public:
  explicit WritebackStarter(int fd) : fd_(fd) {}
  void Upto(size_t bytes) {
    written_ = bytes;
    if (!worker_) worker_ = std::make_unique<SignalledWorker>([this] { Start(); });
    worker_->Signal();
  }
  void Stop() { worker_.reset(); }

 private:
  void Start() {  // on the worker's thread only
    const size_t to = written_;
    ::sync_file_range(fd_, static_cast<off_t>(started_), static_cast<off_t>(to - started_),
                      SYNC_FILE_RANGE_WRITE);  // advisory: a failure shows at the fsync
    started_ = to;
  }

  const int fd_;
  std::atomic<size_t> written_{0};
  size_t started_ = 0;
  std::unique_ptr<SignalledWorker> worker_;
};

}  // namespace internal
}  // namespace incal

#endif  // INCAL_CORE_SRC_WRITEBACK_STARTER_H_
