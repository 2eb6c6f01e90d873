// Making a batch's deferred writes (Durability::kDeferred) durable: one
// syncfs(2) at the end, with the writeback started in the background while
// the batch still runs, so that the end waits only for the last writes.
#ifndef INCAL_DEFERRED_SYNC_H_
#define INCAL_DEFERRED_SYNC_H_

#include <atomic>
#include <memory>
#include <string>

namespace incal {

namespace internal {
class SignalledWorker;
}  // namespace internal

class DeferredSync {
 public:
  // Opens the file system holding `dir` before anything is written to it:
  // syncfs reports a writeback error only to descriptors opened before it,
  // so one opened at the end would miss an error of the kernel's own
  // writeback during the batch. OutputError when `dir` cannot be opened.
  explicit DeferredSync(const std::string& dir);
  ~DeferredSync();
  DeferredSync(const DeferredSync&) = delete;
  DeferredSync& operator=(const DeferredSync&) = delete;

  // Something was written: a background thread syncs what is dirty, at most
  // every kIntervalMs, so that the disk works while the fits do.
  void Written();
  // Stops the background thread and syncs the rest: every deferred write
  // is on disk when it returns. OutputError if this or any background sync
  // failed.
  void Finish();

  static constexpr int kIntervalMs = 50;

 private:
  std::string dir_;
  int fd_ = -1;
  // Kept for Finish: a descriptor told of an error by a background sync
  // is not told again by the final one.
  std::atomic<bool> failed_{false};
  std::unique_ptr<internal::SignalledWorker> worker_;
};

}  // namespace incal

#endif  // INCAL_DEFERRED_SYNC_H_
