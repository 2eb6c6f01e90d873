#include "io/deferred_sync.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>

#include "base/errors.h"
#include "io/fault_injection.h"
#include "io/signalled_worker.h"

namespace incal {

DeferredSync::DeferredSync(const std::string& dir) : dir_(dir) {
  fd_ = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd_ < 0) throw OutputError(dir + ": cannot open the output folder to sync it: " + std::strerror(errno));
  worker_ = std::make_unique<internal::SignalledWorker>(
      [this] {
        if (::syncfs(fd_) != 0) failed_ = true;
      },
      std::chrono::milliseconds(kIntervalMs));
}

DeferredSync::~DeferredSync() {
  worker_.reset();
  if (fd_ >= 0) ::close(fd_);
}

void DeferredSync::Written() { worker_->Signal(); }

void DeferredSync::Finish() {
  worker_->Stop();
  const bool failed = internal::InjectFault("fsync") || ::syncfs(fd_) != 0;
  const int e = errno;
  if (failed || failed_)
    throw OutputError(dir_ + ": cannot sync the outputs to disk" + (failed ? std::string(": ") + std::strerror(e) : ""));
}

}  // namespace incal
