#include "history/history_recorder.h"

namespace incal {

HistoryRecorder::~HistoryRecorder() {
  try {
    Finish();
  } catch (...) {
    // the caller that wanted the error called Finish
  }
}

HistoryDb& HistoryRecorder::Open(const std::string& db_path) {
  std::unique_ptr<HistoryDb>& db = open_[db_path];
  if (!db) db = std::make_unique<HistoryDb>(db_path, HistoryDb::Mode::kWrite);
  return *db;
}

bool HistoryRecorder::Record(const std::string& db_path, const std::string& dir, const std::string& config_sha256,
                             const std::string& data_sha256) {
  CalibrationRecord r = ReadCalibrationRecord(dir);
  r.config_sha256 = config_sha256;
  r.data_sha256 = data_sha256;
  std::lock_guard<std::mutex> lock(db_mutex_);
  return Open(db_path).Record(r);
}

void HistoryRecorder::Submit(const std::string& db_path, CalibrationRecord record) {
  std::unique_lock<std::mutex> lock(queue_mutex_);
  if (error_) std::rethrow_exception(error_);
  if (!writer_.joinable()) {
    stop_ = false;
    writer_ = std::thread([this] { WriteQueued(); });
  }
  changed_.wait(lock, [&] { return queue_.size() < kMaxQueued || error_; });
  if (error_) std::rethrow_exception(error_);
  queue_.emplace_back(db_path, std::move(record));
  changed_.notify_all();
}

void HistoryRecorder::WriteQueued() {
  std::unique_lock<std::mutex> lock(queue_mutex_);
  for (;;) {
    changed_.wait(lock, [&] { return !queue_.empty() || stop_; });
    if (queue_.empty()) return;  // stopped, and nothing left
    std::pair<std::string, CalibrationRecord> next = std::move(queue_.front());
    queue_.pop_front();
    changed_.notify_all();  // room in the queue
    lock.unlock();
    std::exception_ptr failed;
    try {
      std::lock_guard<std::mutex> db_lock(db_mutex_);
      Open(next.first).Record(next.second);
    } catch (...) {
      failed = std::current_exception();
    }
    lock.lock();
    if (failed && !error_) error_ = failed;
    if (error_) queue_.clear();  // the batch stops; these sets are recorded when it is resumed
    changed_.notify_all();
  }
}

void HistoryRecorder::Finish() {
  std::unique_lock<std::mutex> lock(queue_mutex_);
  if (writer_.joinable()) {
    stop_ = true;
    changed_.notify_all();
    lock.unlock();
    writer_.join();
    lock.lock();
  }
  if (error_) {
    std::exception_ptr e = error_;
    error_ = nullptr;
    std::rethrow_exception(e);
  }
}

bool RecordOutputSet(const std::string& db_path, const std::string& dir, const std::string& config_sha256,
                     const std::string& data_sha256) {
  HistoryRecorder recorder;
  return recorder.Record(db_path, dir, config_sha256, data_sha256);
}

}  // namespace incal
