#include <cstdio>

#include "args.h"
#include "commands.h"
#include "history/drift.h"
#include "history/history_db.h"
#include "history/history_outputs.h"
#include "io/output_set.h"
#include "io/paths.h"

namespace incal {
namespace cli {
namespace {

int RunImport(const std::vector<std::string>& rest) {
  Args args("history import", rest, {}, {});
  if (args.positionals().size() < 2) throw UsageError("usage: incal history import DB DIR...");
  HistoryDb db(args.positionals()[0], HistoryDb::Mode::kWrite);
  size_t added = 0, known = 0;
  for (size_t i = 1; i < args.positionals().size(); ++i)
    (db.Record(ReadCalibrationRecord(args.positionals()[i])) ? added : known) += 1;
  std::printf("recorded %zu calibration(s) in %s; %zu already recorded\n", added, db.path().c_str(), known);
  return 0;
}

int RunMergeDatabases(const std::vector<std::string>& rest) {
  Args args("history merge", rest, {}, {});
  if (args.positionals().size() < 2) throw UsageError("usage: incal history merge OUT.db IN.db...");
  HistoryDb out(args.positionals()[0], HistoryDb::Mode::kWrite);
  size_t added = 0, known = 0;
  for (size_t i = 1; i < args.positionals().size(); ++i) {
    const HistoryDb in(args.positionals()[i], HistoryDb::Mode::kRead);
    for (const CalibrationRecord& r : in.Calibrations()) (out.Record(r) ? added : known) += 1;
  }
  std::printf("merged %zu calibration(s) into %s; %zu already there\n", added, out.path().c_str(), known);
  return 0;
}

int RunHistory(const std::vector<std::string>& argv) {
  if (!argv.empty() && argv[0] == "import") return RunImport({argv.begin() + 1, argv.end()});
  if (!argv.empty() && argv[0] == "merge") return RunMergeDatabases({argv.begin() + 1, argv.end()});
  Args args("history", argv, {"--serial", "--since", "--out", "--k", "--trend", "--overdue-days"}, {});
  args.ExpectPositionals(1, "incal history DB [--serial S] [--since DATE] [--out DIR]");
  DriftOptions o;
  if (args.Has("--k")) o.k_sigma = args.Number("--k", 0.5, 100);
  if (args.Has("--trend")) o.trend_calibrations = static_cast<int>(args.Number("--trend", 2, 1000));
  if (args.Has("--overdue-days")) o.overdue_days = static_cast<int>(args.Number("--overdue-days", 0, 100000));
  const HistoryDb db(args.positionals()[0], HistoryDb::Mode::kRead);
  const std::string serial = args.Has("--serial") ? args.Value("--serial") : "";
  std::vector<CalibrationRecord> records = db.Calibrations(serial, args.Has("--since") ? args.Value("--since") : "");
  if (records.empty())
    throw ConfigError(db.path() + ": no calibrations" + (serial.empty() ? std::string("") : " of serial '" + serial + "'") +
                      (args.Has("--since") ? " since " + args.Value("--since") : std::string("")));
  const std::vector<ToolHistory> tools = AnalyseDrift(std::move(records), o);
  std::printf("%s", HistorySummaryText(tools).c_str());
  if (args.Has("--out")) {
    const std::string out = AbsoluteNormalPath(args.Value("--out"));
    WriteOutputSet(out, HistoryOutputs(tools, o), HistoryOutputNames());
    std::printf("wrote %s/{history.csv,fleet.csv,history.json,history.html}\n", out.c_str());
  }
  return 0;
}

}  // namespace

const Command kHistoryCommand = {
    "history", "calibrations of each tool over time, and drift between them",
    "usage: incal history DB [--serial S] [--since DATE] [--out DIR] [--k K] [--trend N] [--overdue-days D]\n"
    "       incal history import DB DIR...\n"
    "       incal history merge OUT.db IN.db...\n\n"
    "Reads the calibration history database DB (what incal fit and incal batch record into;\n"
    "docs/history.md) and prints per tool its calibrations and drift flags: a coefficient whose\n"
    "change since the previous calibration is beyond K combined sigmas (default 4) and beyond the\n"
    "physical limit of its kind, or that moved the same way over the last N calibrations (default\n"
    "3); and the tools not calibrated within D days (default 365; 0: never overdue). --out DIR\n"
    "writes history.csv, fleet.csv (the fleet's spread of each coefficient\n"
    "by month), history.json and history.html. --serial and --since (an ISO date) narrow\n"
    "it to one tool or recent calibrations.\n"
    "import records existing output folders (skipping those already recorded, by their manifest's\n"
    "SHA-256); merge combines shard databases into OUT.db without duplicates.\n"
    "Exit codes: 0; 2 usage error, or a database that is absent, corrupt, read-only (import,\n"
    "merge), another program's or of a newer schema, or holds no calibration of --serial;\n"
    "5 internal error; 6 --out could not be written.\n",
    RunHistory};

}  // namespace cli
}  // namespace incal
