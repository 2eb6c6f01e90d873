// Recording calibrations into history databases kept open for a run (a
// batch's recorder): opening a database per record would checkpoint and
// sync its WAL at every close. Records made in memory are written by one
// writer thread, each in its own transaction and in the order submitted,
// so that a worker goes on to its next fit instead of waiting for SQLite
// (docs/history.md, "Speed").
#ifndef INCAL_HISTORY_RECORDER_H_
#define INCAL_HISTORY_RECORDER_H_

#include <condition_variable>
#include <deque>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <utility>

#include "history/history_db.h"

namespace incal {

class HistoryRecorder {
 public:
  HistoryRecorder() = default;
  ~HistoryRecorder();  // finishes the queue; an error then is dropped (call Finish to see it)
  HistoryRecorder(const HistoryRecorder&) = delete;
  HistoryRecorder& operator=(const HistoryRecorder&) = delete;

  // Now, in the caller's thread: the output set in `dir`, read back from its
  // files. Returns false when it was recorded before.
  bool Record(const std::string& db_path, const std::string& dir, const std::string& config_sha256,
              const std::string& data_sha256);
  // Queued for the writer thread (at most kMaxQueued wait; more blocks). An
  // earlier record's error is thrown here, so a batch stops at the next
  // dataset as it would had the record been written in its own thread.
  void Submit(const std::string& db_path, CalibrationRecord record);
  // Waits until every submitted record is written; throws the first error.
  void Finish();

  static constexpr size_t kMaxQueued = 64;

 private:
  HistoryDb& Open(const std::string& db_path);  // with db_mutex_ held
  void WriteQueued();                           // the writer thread

  std::mutex db_mutex_;  // the connections, one record at a time
  std::map<std::string, std::unique_ptr<HistoryDb>> open_;

  std::mutex queue_mutex_;
  std::condition_variable changed_;
  std::deque<std::pair<std::string, CalibrationRecord>> queue_;
  bool stop_ = false;
  std::exception_ptr error_;
  std::thread writer_;
};

// One output set recorded into the database at `db_path` (created when
// absent), read from its files: `incal history import`, tests.
bool RecordOutputSet(const std::string& db_path, const std::string& dir, const std::string& config_sha256 = "",
                     const std::string& data_sha256 = "");

}  // namespace incal

#endif  // INCAL_HISTORY_RECORDER_H_
