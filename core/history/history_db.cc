#include "history/history_db.h"

#include <sqlite3.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <thread>
#include <unordered_map>
#include <vector>

#include "base/errors.h"

namespace incal {

namespace {

// Schema 2 (docs/history.md). Plain SQL: the same statements create it in
// PostgreSQL but for INTEGER PRIMARY KEY (there: BIGSERIAL / IDENTITY) and
// WITHOUT ROWID (there: nothing; a table is kept in its key's order by
// CLUSTER).
const char* kCalibrationsTable = R"(
CREATE TABLE calibrations (
  id INTEGER PRIMARY KEY,
  manifest_sha256 TEXT NOT NULL UNIQUE,
  serial TEXT NOT NULL,
  tool_type TEXT, operator TEXT, stand TEXT,
  calibrated_at TEXT NOT NULL,
  recorded_at TEXT NOT NULL,
  incal_version TEXT, model TEXT, solver TEXT, objective TEXT, status TEXT,
  config_sha256 TEXT, data_sha256 TEXT, output_dir TEXT,
  validation_split TEXT,
  dev_rms REAL, rb_rms REAL, azim_rms REAL, dev_max REAL, rb_max REAL, azim_max REAL,
  qc_gravity_rms REAL, qc_field_rms_nt REAL, qc_dip_rms_deg REAL,
  reference_gravity REAL, reference_field_nt REAL,
  certificate TEXT,
  n_coefficients INTEGER NOT NULL
);
CREATE INDEX calibrations_by_tool ON calibrations (serial, calibrated_at);
)";
// Schema 2 keeps the coefficients in their key's order (WITHOUT ROWID):
// schema 1's table kept them by rowid with the key as a second index, one
// more page written per record and read through per query.
std::string CoefficientsTable(const std::string& name) {
  return "CREATE TABLE " + name + R"( (
  calibration_id INTEGER NOT NULL REFERENCES calibrations (id),
  position INTEGER NOT NULL,
  name TEXT NOT NULL,
  value REAL NOT NULL,
  sigma REAL,
  unit TEXT,
  kind TEXT,
  PRIMARY KEY (calibration_id, position)
) WITHOUT ROWID;
)";
}
// Schema 1 to 2, inside the opening transaction.
const char* kMigrate1To2 = R"(
INSERT INTO coefficients_2 SELECT calibration_id, position, name, value, sigma, unit, kind FROM coefficients;
DROP TABLE coefficients;
ALTER TABLE coefficients_2 RENAME TO coefficients;
)";

const char* kCalibrationColumns =
    "manifest_sha256, serial, tool_type, operator, stand, calibrated_at, recorded_at, incal_version, model, "
    "solver, objective, status, config_sha256, data_sha256, output_dir, validation_split, dev_rms, rb_rms, "
    "azim_rms, dev_max, rb_max, azim_max, qc_gravity_rms, qc_field_rms_nt, qc_dip_rms_deg, reference_gravity, "
    "reference_field_nt, certificate, n_coefficients";

}  // namespace

// A prepared statement, finalized on scope exit.
class SqlStatement {
 public:
  SqlStatement(sqlite3* db, const std::string& sql, const std::string& path) : path_(path) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &s_, nullptr) != SQLITE_OK)
      throw ConfigError(path + ": " + sqlite3_errmsg(db));
  }
  ~SqlStatement() { sqlite3_finalize(s_); }
  SqlStatement(const SqlStatement&) = delete;
  SqlStatement& operator=(const SqlStatement&) = delete;
  // The text is not copied: it must outlive the statement's next Step.
  void Text(int i, const std::string& v) {
    sqlite3_bind_text(s_, i, v.data(), static_cast<int>(v.size()), SQLITE_STATIC);
  }
  void Real(int i, const std::optional<double>& v) {
    v ? sqlite3_bind_double(s_, i, *v) : sqlite3_bind_null(s_, i);
  }
  void Int(int i, long v) { sqlite3_bind_int64(s_, i, v); }
  // SQLITE_ROW or SQLITE_DONE; anything else is an error naming the file.
  int Step() {
    const int rc = sqlite3_step(s_);
    if (rc != SQLITE_ROW && rc != SQLITE_DONE)
      throw ConfigError(path_ + ": " + sqlite3_errmsg(sqlite3_db_handle(s_)));
    return rc;
  }
  std::string ColumnText(int i) const {
    const unsigned char* t = sqlite3_column_text(s_, i);
    return t ? reinterpret_cast<const char*>(t) : "";
  }
  std::optional<double> ColumnReal(int i) const {
    if (sqlite3_column_type(s_, i) == SQLITE_NULL) return std::nullopt;
    return sqlite3_column_double(s_, i);
  }
  long ColumnInt(int i) const { return static_cast<long>(sqlite3_column_int64(s_, i)); }
  void Reset() {
    sqlite3_reset(s_);
    sqlite3_clear_bindings(s_);
  }

 private:
  sqlite3_stmt* s_ = nullptr;
  std::string path_;
};

namespace {

using Statement = SqlStatement;

constexpr long kMaxCoefficients = 100000;  // beyond any model: a corrupt count

long PragmaInt(sqlite3* db, const char* pragma, const std::string& path) {
  Statement s(db, std::string("PRAGMA ") + pragma, path);
  return s.Step() == SQLITE_ROW ? s.ColumnInt(0) : 0;
}

// The calibrations table's columns after `id`, as record members, in
// kCalibrationColumns' order: the texts, the numbers, then certificate and
// n_coefficients.
using Text = std::string CalibrationRecord::*;
using Number = std::optional<double> CalibrationRecord::*;
constexpr Text kTexts[] = {&CalibrationRecord::manifest_sha256, &CalibrationRecord::serial,
                           &CalibrationRecord::tool_type,       &CalibrationRecord::operator_name,
                           &CalibrationRecord::stand,           &CalibrationRecord::calibrated_at,
                           &CalibrationRecord::recorded_at,     &CalibrationRecord::incal_version,
                           &CalibrationRecord::model,           &CalibrationRecord::solver,
                           &CalibrationRecord::objective,       &CalibrationRecord::status,
                           &CalibrationRecord::config_sha256,   &CalibrationRecord::data_sha256,
                           &CalibrationRecord::output_dir,      &CalibrationRecord::validation_split};
constexpr Number kNumbers[] = {&CalibrationRecord::dev_rms,           &CalibrationRecord::rb_rms,
                               &CalibrationRecord::azim_rms,          &CalibrationRecord::dev_max,
                               &CalibrationRecord::rb_max,            &CalibrationRecord::azim_max,
                               &CalibrationRecord::qc_gravity_rms,    &CalibrationRecord::qc_field_rms_nT,
                               &CalibrationRecord::qc_dip_rms_deg,    &CalibrationRecord::reference_gravity,
                               &CalibrationRecord::reference_field_nT};

// The record's own strings are bound (not copies): it outlives the Step.
void BindRecord(Statement& s, const CalibrationRecord& r) {
  int i = 1;
  for (Text t : kTexts) s.Text(i++, r.*t);
  for (Number v : kNumbers) s.Real(i++, r.*v);
  s.Text(i++, r.certificate);
  s.Int(i, static_cast<long>(r.coefficients.size()));
}

CalibrationRecord ReadRow(const Statement& s) {
  CalibrationRecord r;
  int i = 1;  // column 0 is the id
  for (Text t : kTexts) r.*t = s.ColumnText(i++);
  for (Number v : kNumbers) r.*v = s.ColumnReal(i++);
  r.certificate = s.ColumnText(i);
  return r;
}

}  // namespace

namespace {
constexpr int kBusyTimeoutMs = 60000;
}  // namespace

HistoryDb::HistoryDb(const std::string& path, Mode mode) : path_(path) {
  if (mode == Mode::kRead && !std::filesystem::exists(path))
    throw ConfigError(path + ": no such history database");
  const int flags = mode == Mode::kRead ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
  if (sqlite3_open_v2(path.c_str(), &db_, flags | SQLITE_OPEN_NOMUTEX, nullptr) != SQLITE_OK) {
    const std::string why = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw ConfigError(path + ": cannot open the history database: " + why);
  }
  sqlite3_busy_timeout(db_, kBusyTimeoutMs);  // shards writing at once wait for each other's transactions
  try {
    if (mode == Mode::kWrite && sqlite3_db_readonly(db_, "main") == 1)
      throw ConfigError(path + ": the history database is read-only; nothing was recorded");
    CheckOrCreate(mode);
  } catch (...) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

HistoryDb::~HistoryDb() {
  insert_calibration_.reset();  // statements before their connection
  insert_coefficient_.reset();
  sqlite3_close(db_);
}

void HistoryDb::Fail(const std::string& what) const { throw ConfigError(path_ + ": " + what); }

void HistoryDb::Execute(const std::string& sql, bool retry_while_busy) const {
  const auto give_up =
      std::chrono::steady_clock::now() + std::chrono::milliseconds(retry_while_busy ? kBusyTimeoutMs : 0);
  for (int attempt = 0;; ++attempt) {
    char* err = nullptr;
    const int rc = sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err);
    if (rc == SQLITE_OK) return;
    const std::string why = err ? err : sqlite3_errmsg(db_);
    sqlite3_free(err);
    if (!retry_while_busy || (rc & 0xff) != SQLITE_BUSY || std::chrono::steady_clock::now() > give_up) Fail(why);
    std::this_thread::sleep_for(std::chrono::milliseconds(std::min(50, 1 + attempt)));
  }
}

void HistoryDb::CheckOrCreate(Mode mode) {
  if (mode == Mode::kWrite) {
    Execute("PRAGMA journal_mode = WAL", true);
    // In WAL mode NORMAL keeps every commit atomic (a killed writer leaves
    // whole records); only a power failure may lose the latest ones, which
    // their output sets still hold (history import records them again).
    Execute("PRAGMA synchronous = NORMAL");
  }
  // Reading the whole history maps the file instead of a read call per page.
  Execute("PRAGMA mmap_size = 1073741824");
  // One writer at a time creates the schema; the others then see it.
  if (mode == Mode::kWrite) Execute("BEGIN IMMEDIATE", true);
  const long app = PragmaInt(db_, "application_id", path_);
  const long version = PragmaInt(db_, "user_version", path_);
  const long tables = [&] {
    Statement s(db_, "SELECT count(*) FROM sqlite_master", path_);
    return s.Step() == SQLITE_ROW ? s.ColumnInt(0) : 0;
  }();
  auto refuse = [&](const std::string& why) {
    if (mode == Mode::kWrite) Execute("ROLLBACK");
    Fail(why);
  };
  if (app != kApplicationId && (app != 0 || tables > 0))
    refuse("not an incal history database (application_id " + std::to_string(app) + ", " +
           std::to_string(tables) + " tables): another program's; nothing was changed");
  if (version > kSchemaVersion)
    refuse("history schema version " + std::to_string(version) + " is newer than this incal's (" +
           std::to_string(kSchemaVersion) + "); use a newer incal");
  if (app == 0 && tables == 0) {
    if (mode == Mode::kRead) Fail("an empty database, not an incal history database");
    Execute(kCalibrationsTable);
    Execute(CoefficientsTable("coefficients"));
    Execute("PRAGMA application_id = " + std::to_string(kApplicationId));
    Execute("PRAGMA user_version = " + std::to_string(kSchemaVersion));
  } else if (version < 1) {
    refuse("an incal history database without a schema version; nothing was changed");
  }
  // Older schemas: read as they are (their columns are schema 2's), migrated
  // one step per version when written, all in this transaction.
  if (mode == Mode::kWrite && app == kApplicationId && version == 1) {
    Execute(CoefficientsTable("coefficients_2"));
    Execute(kMigrate1To2);
    Execute("PRAGMA user_version = 2");
  }
  if (mode == Mode::kWrite) Execute("COMMIT");
}

bool HistoryDb::Record(const CalibrationRecord& r) {
  // Prepared once per connection: preparing them cost a third of a record.
  if (!insert_calibration_) {
    insert_calibration_ = std::make_unique<SqlStatement>(
        db_,
        std::string("INSERT OR IGNORE INTO calibrations (") + kCalibrationColumns +
            ") VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)",
        path_);
    insert_coefficient_ = std::make_unique<SqlStatement>(
        db_,
        "INSERT INTO coefficients (calibration_id, position, name, value, sigma, unit, kind) "
        "VALUES (?, ?, ?, ?, ?, ?, ?)",
        path_);
  }
  SqlStatement& insert = *insert_calibration_;
  SqlStatement& coefficient = *insert_coefficient_;
  Execute("BEGIN IMMEDIATE", true);
  try {
    BindRecord(insert, r);
    insert.Step();
    insert.Reset();
    if (sqlite3_changes(db_) == 0) {
      Execute("COMMIT");
      return false;
    }
    const long id = static_cast<long>(sqlite3_last_insert_rowid(db_));
    for (size_t i = 0; i < r.coefficients.size(); ++i) {
      const RecordedCoefficient& c = r.coefficients[i];
      coefficient.Int(1, id);
      coefficient.Int(2, static_cast<long>(i));
      coefficient.Text(3, c.name);
      coefficient.Real(4, c.value);
      coefficient.Real(5, c.sigma);
      coefficient.Text(6, c.unit);
      coefficient.Text(7, c.kind);
      coefficient.Step();
      coefficient.Reset();
    }
    Execute("COMMIT");
    return true;
  } catch (...) {
    insert.Reset();
    coefficient.Reset();
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

std::vector<CalibrationRecord> HistoryDb::Calibrations(const std::string& serial, const std::string& since) const {
  std::string where = " WHERE 1 = 1";
  if (!serial.empty()) where += " AND serial = ?1";
  if (!since.empty()) where += " AND calibrated_at >= ?2";
  auto bind = [&](Statement& s) {
    if (!serial.empty()) s.Text(1, serial);
    if (!since.empty()) s.Text(2, since);
  };
  Statement s(db_, std::string("SELECT id, ") + kCalibrationColumns + " FROM calibrations" + where +
                       " ORDER BY serial, calibrated_at, id",
              path_);
  bind(s);
  std::vector<CalibrationRecord> out;
  std::vector<long> counts;
  std::unordered_map<long, size_t> index;  // calibration id -> position in out
  while (s.Step() == SQLITE_ROW) {
    index[s.ColumnInt(0)] = out.size();
    out.push_back(ReadRow(s));
    counts.push_back(s.ColumnInt(29));
    if (counts.back() < 0 || counts.back() > kMaxCoefficients)
      Fail("calibration of '" + out.back().serial + "' at " + out.back().calibrated_at + " lists " +
           std::to_string(counts.back()) + " coefficients; expected 0 to " + std::to_string(kMaxCoefficients));
  }
  // Every coefficient in one pass (one statement, not one per calibration),
  // in the table's order, each put at its position: ordering by the key
  // would visit the rows through the key's index, twice the reading.
  for (size_t i = 0; i < out.size(); ++i) out[i].coefficients.resize(static_cast<size_t>(counts[i]));
  std::vector<long> seen(out.size(), 0);
  const std::string which =
      serial.empty() && since.empty() ? "" : " WHERE calibration_id IN (SELECT id FROM calibrations" + where + ")";
  Statement c(db_, "SELECT calibration_id, position, name, value, sigma, unit, kind FROM coefficients" + which, path_);
  bind(c);
  while (c.Step() == SQLITE_ROW) {
    auto it = index.find(c.ColumnInt(0));
    if (it == index.end()) continue;
    const long position = c.ColumnInt(1);
    CalibrationRecord& r = out[it->second];
    if (position < 0 || position >= counts[it->second])
      Fail("calibration of '" + r.serial + "' at " + r.calibrated_at + " lists " + std::to_string(counts[it->second]) +
           " coefficients but holds one at position " + std::to_string(position));
    RecordedCoefficient& k = r.coefficients[static_cast<size_t>(position)];
    k.name = c.ColumnText(2);
    k.value = c.ColumnReal(3).value_or(NAN);
    k.sigma = c.ColumnReal(4);
    k.unit = c.ColumnText(5);
    k.kind = c.ColumnText(6);
    ++seen[it->second];
  }
  for (size_t i = 0; i < out.size(); ++i)
    if (seen[i] != counts[i])
      Fail("calibration of '" + out[i].serial + "' at " + out[i].calibrated_at + " lists " + std::to_string(counts[i]) +
           " coefficients but holds " + std::to_string(seen[i]));
  return out;
}

}  // namespace incal
