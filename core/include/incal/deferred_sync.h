// Making a batch's deferred writes (Durability::kDeferred) durable: one
// syncfs(2) at the end, with the writeback started in the background while
// the batch still runs, so that the end waits only for the last writes.
#ifndef INCAL_DEFERRED_SYNC_H_
#define INCAL_DEFERRED_SYNC_H_

#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

namespace incal {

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

  // Something was written: the background thread syncs what is dirty at
  // most every `interval_ms`, so that the disk works while the fits do.
  void Written();
  // Stops the background thread and syncs the rest: every deferred write
  // is on disk when it returns. OutputError if this or any background sync
  // failed.
  void Finish();

  static constexpr int kIntervalMs = 50;

 private:
  void Run();

  std::string dir_;
  int fd_ = -1;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool written_ = false, stop_ = false, failed_ = false;
  std::thread thread_;
};

}  // namespace incal

#endif  // INCAL_DEFERRED_SYNC_H_
