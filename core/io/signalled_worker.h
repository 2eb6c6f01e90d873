// A background thread that runs one piece of work whenever it is signalled
// (internal header): the batch's background syncs and a large file's early
// write-back.
#ifndef INCAL_CORE_SRC_SIGNALLED_WORKER_H_
#define INCAL_CORE_SRC_SIGNALLED_WORKER_H_

#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

namespace incal {
namespace internal {

class SignalledWorker {
 public:
  // After each run of `work` the thread rests for `rest` before it looks
  // for the next signal, so that signals coming fast cost one run per rest.
  explicit SignalledWorker(std::function<void()> work, std::chrono::milliseconds rest = {});
  ~SignalledWorker() { Stop(); }
  SignalledWorker(const SignalledWorker&) = delete;
  SignalledWorker& operator=(const SignalledWorker&) = delete;

  // Asks for a run; signals while one is pending are one run.
  void Signal();
  // No further runs; waits for a run in progress.
  void Stop();

 private:
  void Run();

  std::function<void()> work_;
  std::chrono::milliseconds rest_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool signalled_ = false, stop_ = false;
  std::thread thread_;
};

}  // namespace internal
}  // namespace incal

#endif  // INCAL_CORE_SRC_SIGNALLED_WORKER_H_
