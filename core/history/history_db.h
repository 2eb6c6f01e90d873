// The calibration history database (docs/history.md): SQLite, one row per
// calibration and one per coefficient, a versioned schema marked as
// incal's (application_id), written in WAL mode with one transaction per
// calibration so that concurrent writers (batch shards) lose nothing and a
// killed writer leaves a whole record or none.
#ifndef INCAL_HISTORY_DB_H_
#define INCAL_HISTORY_DB_H_

#include <memory>
#include <string>
#include <vector>

#include "history/calibration_record.h"

struct sqlite3;

namespace incal {

class SqlStatement;

class HistoryDb {
 public:
  static constexpr int kSchemaVersion = 2;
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
  // retry_while_busy: retried while another connection holds a lock that
  // SQLite returns at once instead of waiting for (switching a new file to
  // WAL while another writer opens it), up to the busy timeout.
  void Execute(const std::string& sql, bool retry_while_busy = false) const;
  void CheckOrCreate(Mode mode);
  [[noreturn]] void Fail(const std::string& what) const;
  std::string path_;
  sqlite3* db_ = nullptr;
  std::unique_ptr<SqlStatement> insert_calibration_, insert_coefficient_;  // prepared at the first Record
};

}  // namespace incal

#endif  // INCAL_HISTORY_DB_H_
