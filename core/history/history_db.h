// The calibration history database (docs/history.md): SQLite, one row per
// calibration and one per coefficient, a versioned schema marked as
// incal's (application_id), written in WAL mode with one transaction per
// calibration so that concurrent writers (batch shards) lose nothing and a
// killed writer leaves a whole record or none.
#ifndef INCAL_HISTORY_DB_H_
#define INCAL_HISTORY_DB_H_

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "history/calibration_record.h"

struct sqlite3;

namespace incal {

class HistoryDb {
 public:
  static constexpr int kSchemaVersion = 1;
  static constexpr int kApplicationId = 0x696e6361;  // "inca"

  enum class Mode { kRead, kWrite };
  // Opens (kWrite: creates when absent) and checks it is incal's and of a
  // schema this incal reads; older schemas are migrated (kWrite). Throws
  // ConfigError naming the file: not a database, another program's, a newer
  // schema, read-only for kWrite, absent for kRead.
  HistoryDb(const std::string& path, Mode mode);
  ~HistoryDb();
  HistoryDb(const HistoryDb&) = delete;
  HistoryDb& operator=(const HistoryDb&) = delete;

  // One calibration, atomically. Returns false when its output set (its
  // manifest hash) is already recorded; nothing is written then.
  bool Record(const CalibrationRecord& r);
  // Calibrations in time order per tool (serial, calibrated_at, id): all,
  // or one serial's, from `since` (an ISO date or time) on.
  std::vector<CalibrationRecord> Calibrations(const std::string& serial = "", const std::string& since = "") const;
  const std::string& path() const { return path_; }

 private:
  void Execute(const std::string& sql) const;
  void CheckOrCreate(Mode mode);
  [[noreturn]] void Fail(const std::string& what) const;
  std::string path_;
  sqlite3* db_ = nullptr;
};

// Records the output set in `dir` into the database at `db_path` (created
// when absent); config and data hashes as the caller knows them. Returns
// false when the set was recorded before.
bool RecordOutputSet(const std::string& db_path, const std::string& dir, const std::string& config_sha256 = "",
                     const std::string& data_sha256 = "");

// Records output sets into databases kept open (one connection each, used
// one record at a time): a batch's recorder. Opening a database per record
// would checkpoint and sync its WAL at every close. Thread-safe.
class HistoryRecorder {
 public:
  bool Record(const std::string& db_path, const std::string& dir, const std::string& config_sha256,
              const std::string& data_sha256);

 private:
  std::mutex mutex_;
  std::map<std::string, std::unique_ptr<HistoryDb>> open_;
};

// SHA-256 (hex) of a file's bytes, read in pieces; "" when it cannot be read.
std::string FileSha256(const std::string& path);

}  // namespace incal

#endif  // INCAL_HISTORY_DB_H_
