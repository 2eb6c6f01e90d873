// The calibration history (docs/history.md): drift flags on a simulated
// fleet whose coefficients change by known amounts, concurrent and killed
// writers, import without duplicates, and bad databases.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "fit/fit.h"
#include "history/drift.h"
#include "history/history_db.h"
#include "history/history_recorder.h"
#include "jobs/simulate.h"
#include "outputs/fit_outputs.h"
#include "test_support.h"

namespace incal {
namespace {

// One tool's truth for month m (1..3): the simulator's draw for the tool,
// with `change` applied in month 3 (and `creep` per month).
struct ToolPlan {
  std::string serial;
  std::string coefficient;
  double change = 0;  // added in month 3
  double creep = 0;   // added each month after the first
};

std::string FitMonth(const test::TempDir& dir, const ToolPlan& t, int month, const std::vector<double>& truth,
                     const std::vector<std::string>& names, unsigned long seed) {
  SimulationConfig sc = test::StandConfig("linear21", {}, seed);
  for (size_t i = 0; i < names.size(); ++i) sc.values[names[i]] = truth[i];
  if (!t.coefficient.empty()) sc.values[t.coefficient] += (month == 3 ? t.change : 0.0) + (month - 1) * t.creep;
  const Simulation sim = Simulate(sc, test::BuildPlugins());
  FitConfig fc = test::FitConfigFor(sc);
  fc.tool.serial = t.serial;
  fc.tool.date = "2026-0" + std::to_string(month) + "-01";
  const std::string out = (dir.path() / (t.serial + "-" + std::to_string(month))).string();
  const FitResult r = Fit(fc, test::BuildPlugins(), std::make_shared<Dataset>(sim.data));
  EXPECT_EQ(r.status, FitStatus::kConverged);
  WriteFitOutputs(r, out, Durability::kDeferred);
  return out;
}

TEST(History, FlagsExactlyTheToolsChangedBeyondNoiseWithTheirCoefficients) {
  test::TempDir dir("history-fleet");
  const std::string db = (dir.path() / "h.db").string();
  // Noise: 20 nT and 1e-4 g per axis over 224 stations (StandConfig), so a
  // magnetometer bias has a sigma of a few nT and a scale of about 5e-5.
  const std::vector<ToolPlan> plans = {
      {"T1", "", 0, 0},
      {"T2", "B_Bx", 300.0, 0},        // a bias that moved by 300 nT: flagged
      {"T3", "K_Gx", 2e-3 * 5e-5, 0},  // a scale moved by 2000 ppm: flagged
      {"T4", "B_By", 2.0, 0},          // 2 nT, within the noise: not flagged
      {"T5", "Qr4", 1e-5, 0},          // 0.0006 deg, within the noise: not flagged
  };
  for (size_t t = 0; t < plans.size(); ++t) {
    const Simulation draw = Simulate(test::StandConfig("linear21", {}, 100 + t), test::BuildPlugins());
    for (int month = 1; month <= 3; ++month)
      ASSERT_TRUE(RecordOutputSet(db, FitMonth(dir, plans[t], month, draw.truth, draw.names, 1000 + 10 * t + month)));
  }
  const std::vector<ToolHistory> tools = AnalyseDrift(HistoryDb(db, HistoryDb::Mode::kRead).Calibrations(), {});
  ASSERT_EQ(tools.size(), plans.size());
  for (size_t t = 0; t < plans.size(); ++t) {
    SCOPED_TRACE(plans[t].serial);
    EXPECT_EQ(tools[t].calibrations.size(), 3u);
    std::vector<std::string> flagged;
    for (const auto& c : tools[t].changes.back())
      if (c.drift) flagged.push_back(tools[t].Of(2, c).name);
    const bool changed = plans[t].serial == "T2" || plans[t].serial == "T3";
    EXPECT_EQ(flagged, changed ? std::vector<std::string>{plans[t].coefficient} : std::vector<std::string>{});
    EXPECT_EQ(tools[t].flagged(), changed);
  }
}

CalibrationRecord Synthetic(const std::string& serial, int i) {
  CalibrationRecord r;
  r.manifest_sha256 = serial + "-" + std::to_string(i);
  r.serial = serial;
  r.calibrated_at = "2026-01-01T00:00:00Z";
  r.recorded_at = r.calibrated_at;
  r.status = "converged";
  for (int k = 0; k < 21; ++k) r.coefficients.push_back({"C" + std::to_string(k), 1.0 + k, 0.01, "g", "scale"});
  return r;
}

// Children record `n` synthetic calibrations each; returns their pids.
std::vector<pid_t> StartWriters(const std::string& db, int writers, int n) {
  std::vector<pid_t> pids;
  for (int w = 0; w < writers; ++w) {
    const pid_t pid = fork();
    if (pid == 0) {
      int code = 0;
      try {
        HistoryDb h(db, HistoryDb::Mode::kWrite);
        for (int i = 0; i < n; ++i)
          if (!h.Record(Synthetic("W" + std::to_string(w), i))) code = 3;
      } catch (const std::exception& e) {
        std::fprintf(stderr, "writer %d: %s\n", w, e.what());
        code = 2;
      } catch (...) {
        code = 2;
      }
      _exit(code);
    }
    pids.push_back(pid);
  }
  return pids;
}

TEST(History, FourWritersAtOnceLoseNothing) {
  test::TempDir dir("history-writers");
  const std::string db = (dir.path() / "h.db").string();
  for (pid_t pid : StartWriters(db, 4, 200)) {
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << status;
  }
  const std::vector<CalibrationRecord> all = HistoryDb(db, HistoryDb::Mode::kRead).Calibrations();
  ASSERT_EQ(all.size(), 800u);
  for (const auto& r : all) ASSERT_EQ(r.coefficients.size(), 21u);  // Calibrations() also checks each count
}

TEST(History, AWriterKilledMidRecordLeavesWholeRecordsOnly) {
  test::TempDir dir("history-kill");
  const std::string db = (dir.path() / "h.db").string();
  { HistoryDb create(db, HistoryDb::Mode::kWrite); }
  const pid_t pid = StartWriters(db, 1, 100000)[0];
  // Killed once it has recorded something (however fast the machine).
  for (int i = 0; i < 2000 && HistoryDb(db, HistoryDb::Mode::kRead).Calibrations().size() < 20; ++i) usleep(5000);
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  const std::vector<CalibrationRecord> all = HistoryDb(db, HistoryDb::Mode::kRead).Calibrations();
  EXPECT_GE(all.size(), 1u);
  for (const auto& r : all) ASSERT_EQ(r.coefficients.size(), 21u);
  HistoryDb again(db, HistoryDb::Mode::kWrite);  // still usable
  EXPECT_TRUE(again.Record(Synthetic("after", 0)));
}

TEST(History, ImportThenRecordingTheSameSetsAddsNoDuplicates) {
  test::TempDir dir("history-import");
  test::WriteStand(dir);
  ASSERT_EQ(test::RunIncal("fit fit.yaml --out a --quiet", dir.path().string()).exit_code, 0);
  ASSERT_EQ(test::RunIncal("fit fit.yaml --out b --quiet", dir.path().string()).exit_code, 0);
  const test::CommandResult imp = test::RunIncal("history import h.db a b", dir.path().string());
  EXPECT_EQ(imp.exit_code, 0) << imp.output;
  EXPECT_NE(imp.output.find("recorded 2 calibration(s)"), std::string::npos) << imp.output;
  const test::CommandResult again = test::RunIncal("history import h.db a", dir.path().string());
  EXPECT_NE(again.output.find("recorded 0 calibration(s) in h.db; 1 already recorded"), std::string::npos)
      << again.output;
  EXPECT_FALSE(RecordOutputSet((dir.path() / "h.db").string(), (dir.path() / "b").string()));
  // A fit recorded as it is made, then merged with a shard's database.
  ASSERT_EQ(test::RunIncal("fit fit.yaml --out c --quiet --record shard.db", dir.path().string()).exit_code, 0);
  const test::CommandResult merge = test::RunIncal("history merge h.db shard.db shard.db", dir.path().string());
  EXPECT_NE(merge.output.find("merged 1 calibration(s) into h.db; 1 already there"), std::string::npos)
      << merge.output;
  EXPECT_EQ(HistoryDb((dir.path() / "h.db").string(), HistoryDb::Mode::kRead).Calibrations().size(), 3u);
}

// The shell's output of `sqlite3 DB SQL`.
std::string Sqlite(const std::string& db, const std::string& sql) {
  const std::string out = db + ".out";
  EXPECT_EQ(std::system(("sqlite3 '" + db + "' \"" + sql + "\" > '" + out + "'").c_str()), 0) << sql;
  return test::ReadFile(out);
}

TEST(History, ASchema1DatabaseIsReadAndMigratedWithEveryRecord) {
  test::TempDir dir("history-migrate");
  const std::string db = (dir.path() / "h.db").string();
  {
    HistoryDb h(db, HistoryDb::Mode::kWrite);
    for (int i = 0; i < 3; ++i) ASSERT_TRUE(h.Record(Synthetic("M", i)));
  }
  // Back to schema 1 as docs/history.md gives it: the coefficients by rowid.
  Sqlite(db,
         "BEGIN; CREATE TABLE c1 (calibration_id INTEGER NOT NULL REFERENCES calibrations (id), position INTEGER NOT "
         "NULL, name TEXT NOT NULL, value REAL NOT NULL, sigma REAL, unit TEXT, kind TEXT, PRIMARY KEY "
         "(calibration_id, position)); INSERT INTO c1 SELECT * FROM coefficients; DROP TABLE coefficients; ALTER "
         "TABLE c1 RENAME TO coefficients; PRAGMA user_version = 1; COMMIT;");
  ASSERT_EQ(Sqlite(db, "PRAGMA user_version"), "1\n");
  const std::vector<CalibrationRecord> before = HistoryDb(db, HistoryDb::Mode::kRead).Calibrations();
  ASSERT_EQ(before.size(), 3u);
  EXPECT_EQ(Sqlite(db, "PRAGMA user_version"), "1\n") << "reading does not migrate";
  { HistoryDb h(db, HistoryDb::Mode::kWrite); }
  EXPECT_EQ(Sqlite(db, "PRAGMA user_version"), "2\n");
  EXPECT_NE(Sqlite(db, "SELECT sql FROM sqlite_master WHERE name = 'coefficients'").find("WITHOUT ROWID"),
            std::string::npos);
  const std::vector<CalibrationRecord> after = HistoryDb(db, HistoryDb::Mode::kRead).Calibrations();
  ASSERT_EQ(after.size(), before.size());
  for (size_t i = 0; i < after.size(); ++i) {
    EXPECT_EQ(after[i].manifest_sha256, before[i].manifest_sha256);
    ASSERT_EQ(after[i].coefficients.size(), before[i].coefficients.size());
    for (size_t k = 0; k < after[i].coefficients.size(); ++k) {
      EXPECT_EQ(after[i].coefficients[k].name, before[i].coefficients[k].name);
      EXPECT_EQ(after[i].coefficients[k].value, before[i].coefficients[k].value);
    }
  }
}

TEST(History, RefusesBadDatabasesNamingThem) {
  test::TempDir dir("history-bad");
  auto run = [&](const std::string& args) { return test::RunIncal("history " + args, dir.path().string()); };
  auto expect = [&](const test::CommandResult& r, const std::string& text) {
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find(text), std::string::npos) << "expected '" << text << "' in: " << r.output;
  };
  test::WriteFile((dir.path() / "corrupt.db").string(), std::string(4096, 'x'));
  expect(run("corrupt.db"), "corrupt.db: ");
  expect(run("absent.db"), "absent.db: no such history database");
  ASSERT_EQ(std::system(("sqlite3 '" + (dir.path() / "other.db").string() + "' 'CREATE TABLE t (x)'").c_str()), 0);
  expect(run("other.db"), "other.db: not an incal history database");
  expect(run("import other.db x"), "other.db: not an incal history database");
  {
    HistoryDb h((dir.path() / "h.db").string(), HistoryDb::Mode::kWrite);
    HistoryDb torn((dir.path() / "torn.db").string(), HistoryDb::Mode::kWrite);
    ASSERT_TRUE(torn.Record(Synthetic("X", 0)));
  }
  expect(run("h.db --serial NOPE"), "h.db: no calibrations of serial 'NOPE'");
  // A count no model has (edited, or a corrupt page): refused before memory is spent on it.
  Sqlite((dir.path() / "torn.db").string(), "UPDATE calibrations SET n_coefficients = 1000000000");
  expect(run("torn.db"), "torn.db: calibration of 'X' at 2026-01-01T00:00:00Z lists 1000000000 coefficients; "
                         "expected 0 to 100000");
  Sqlite((dir.path() / "torn.db").string(), "UPDATE calibrations SET n_coefficients = 22");
  expect(run("torn.db"), "lists 22 coefficients but holds 21");
  ASSERT_EQ(std::system(("sqlite3 '" + (dir.path() / "h.db").string() + "' 'PRAGMA user_version = 9'").c_str()), 0);
  expect(run("h.db"), "history schema version 9 is newer than this incal's (2)");
  { HistoryDb h((dir.path() / "ro.db").string(), HistoryDb::Mode::kWrite); }
  std::filesystem::permissions(dir.path() / "ro.db", std::filesystem::perms::owner_read);
  if (::geteuid() != 0) expect(run("import ro.db x"), "ro.db: the history database is read-only");
}

}  // namespace
}  // namespace incal
