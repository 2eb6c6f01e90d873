// incal batch: failures isolated, outputs equal plain fits, SIGINT and
// resume, shards and merge, Slurm variables, fleet outliers, config errors.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>
#include <tuple>

#include <gtest/gtest.h>

#include "base/errors.h"
#include "base/sha256.h"
#include "history/history_db.h"
#include "io/output_set.h"
#include "jobs/batch.h"
#include "jobs/simulate.h"
#include "test_support.h"

namespace incal {
namespace {

namespace fs = std::filesystem;
using test::ReadFile;
using test::RunIncal;
using test::TempDir;
using test::WriteFile;

// `count` simulated tools in dir/fleet/T01.csv..., with `positions` stations
// each (a grid over 6 inclinations x 8 toolfaces x azimuths), and dir/fit.yaml.
void WriteFleet(const TempDir& dir, int count, int azimuths = 2, int first = 1) {
  for (int i = first; i < first + count; ++i) {
    SimulationConfig sim = test::StandConfig("linear21", {}, 500 + i);
    sim.schedule.inc_deg = {15, 45, 75, 105, 135, 165};
    sim.schedule.azi_deg.clear();
    for (int a = 0; a < azimuths; ++a) sim.schedule.azi_deg.push_back(360.0 * a / azimuths);
    sim.output_dir = dir / "tmp";
    WriteSimulation(sim, Simulate(sim, test::BuildPlugins()));
    char name[32];
    std::snprintf(name, sizeof name, "T%02d.csv", i);
    fs::create_directories(dir / "fleet");
    fs::rename(dir / "tmp/stand.csv", dir / ("fleet/" + std::string(name)));
  }
  std::string fit = test::kStandFitConfig;
  fit.replace(fit.find("data/stand.csv"), 14, "fleet/T01.csv");
  WriteFile(dir / "fit.yaml", fit);
}

// A CSV without one column (time_ms differs from run to run).
std::string WithoutColumn(const std::string& csv, const std::string& column) {
  std::istringstream in(csv);
  std::string line, out;
  long drop = -1;
  for (bool header = true; std::getline(in, line); header = false) {
    std::vector<std::string> f;
    bool quoted = false;
    f.emplace_back();
    for (char c : line) {
      if (c == '"') quoted = !quoted;
      if (c == ',' && !quoted) f.emplace_back();
      else f.back() += c;
    }
    if (header)
      for (size_t i = 0; i < f.size(); ++i)
        if (f[i] == column) drop = static_cast<long>(i);
    for (size_t i = 0; i < f.size(); ++i)
      if (static_cast<long>(i) != drop) out += f[i] + ",";
    out += "\n";
  }
  return out;
}

// report.json without its timings.
std::string WithoutTimes(const std::string& json) {
  const size_t t = json.find("\"time_ms\"");
  return t == std::string::npos ? json : json.substr(0, t);
}

TEST(Batch, FailedDatasetsAreRowsAndGoodOnesEqualPlainFits) {
  TempDir dir("batch-mixed");
  WriteFleet(dir, 3);
  WriteFile(dir / "fleet/T04.csv", "station,inc,tf,azi,gx,gy,gz,bx,by,bz\nS1,10,20,30,1,2,x3,4,5,6\n");  // malformed
  // Rank-deficient: four stations at one position.
  WriteFile(dir / "fleet/T05.csv", "station,inc,tf,azi,gx,gy,gz,bx,by,bz\n"
                                   "S1,45,0,0,0,14142,14142,0,20000,30000\nS2,45,0,0,0,14142,14142,0,20000,30000\n"
                                   "S3,45,0,0,0,14142,14142,0,20000,30000\nS4,45,0,0,0,14142,14142,0,20000,30000\n");
  WriteFleet(dir, 1, 2, 6);  // T06: fitted with one iteration allowed (manifest), so not converged
  WriteFleet(dir, 1, 2, 7);  // T07: a manifest value that is not YAML, a config error of its row alone
  WriteFile(dir / "manifest.csv", "path,serial,solver.options.max_iterations\n"
                                  "fleet/T01.csv,SN-1,\nfleet/T02.csv,SN-2,\nfleet/T03.csv,SN-3,\n"
                                  "fleet/T04.csv,SN-4,\nfleet/T05.csv,SN-5,\nfleet/T06.csv,SN-6,1\n"
                                  "fleet/T07.csv,SN-7,[\n");
  WriteFile(dir / "batch.yaml", "base: fit.yaml\ndatasets: {manifest: manifest.csv}\noutput: {dir: out}\n");
  const auto r = RunIncal("batch batch.yaml --jobs 2 --quiet", dir.path().string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  const std::string summary = ReadFile(dir / "out/summary.csv");
  auto row = [&](const std::string& name) {
    const size_t p = summary.find("," + name + ",");
    return p == std::string::npos ? std::string() : summary.substr(p, summary.find('\n', p) - p);
  };
  EXPECT_NE(row("T04").find(",error,3,"), std::string::npos) << row("T04");
  EXPECT_NE(row("T04").find("'x3' is not a number"), std::string::npos) << "the reason";
  EXPECT_NE(row("T05").find(",SN-5,"), std::string::npos);
  EXPECT_EQ(row("T05").find(",converged,"), std::string::npos) << row("T05");
  EXPECT_NE(row("T06").find(",not_converged,1,"), std::string::npos) << row("T06");
  EXPECT_NE(row("T07").find(",error,2,"), std::string::npos) << row("T07");
  EXPECT_NE(row("T07").find("max_iterations"), std::string::npos) << row("T07");
  for (const char* good : {"T01", "T02", "T03"}) {
    EXPECT_NE(row(good).find(",converged,0,"), std::string::npos) << row(good);
    // The same fit as `incal fit` of that dataset with the manifest's settings.
    const std::string serial = std::string("SN-") + good[2];
    ASSERT_EQ(RunIncal(std::string("fit fit.yaml --quiet --data fleet/") + good + ".csv --out plain/" + good +
                           " --set tool.serial=" + serial, dir.path().string()).exit_code, 0);
    for (const char* f : {"coefficients.yaml", "stations.csv", "report.html"})
      EXPECT_EQ(ReadFile(dir / ("out/" + std::string(good) + "/" + f)), ReadFile(dir / ("plain/" + std::string(good) + "/" + f)))
          << good << " " << f;
    EXPECT_EQ(WithoutTimes(ReadFile(dir / ("out/" + std::string(good) + "/report.json"))),
              WithoutTimes(ReadFile(dir / ("plain/" + std::string(good) + "/report.json"))));
  }
  EXPECT_FALSE(fs::exists(dir / "out/T04")) << "nothing written for a data error";
}

size_t Records(const std::string& dir) {
  size_t n = 0;
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir)) n += e.path().extension() == ".json";
  return n;
}

TEST(Batch, InterruptedRunResumesToTheSameResult) {
  TempDir dir("batch-resume");
  WriteFleet(dir, 24);
  WriteFile(dir / "batch.yaml", "base: fit.yaml\ndatasets: {glob: fleet/*.csv}\n");
  ASSERT_EQ(RunIncal("batch batch.yaml --out whole --jobs 1 --quiet", dir.path().string()).exit_code, 0);

  // A Ctrl-C at a known point, not after a sleep: SIGINT at the 7th rename,
  // the 4th dataset's set (each dataset renames its set, then its record).
  // The running fit finishes, no other starts.
  const auto stopped = RunIncal("batch batch.yaml --out part --jobs 1 --quiet", dir.path().string(),
                                "INCAL_FAULT_INJECT=rename:7:sigint");
  EXPECT_EQ(stopped.exit_code, 130) << stopped.output;
  const size_t done = Records(dir / "part/.incal-batch/rows");
  EXPECT_EQ(done, 4u) << "the dataset being written when Ctrl-C came finishes; no more start";
  EXPECT_FALSE(fs::exists(dir / "part/summary.csv")) << "no summary that looks complete";
  // Every folder present is a complete set (the unfinished ones were never started).
  for (const auto& e : fs::directory_iterator(dir / "part")) {
    if (!e.is_directory() || e.path().filename() == ".incal-batch") continue;
    std::string why;
    EXPECT_TRUE(VerifyOutputSet(e.path().string(), &why)) << e.path() << ": " << why;
  }
  const auto resumed = RunIncal("batch batch.yaml --out part --jobs 2", dir.path().string());
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find(std::to_string(done) + " resumed from complete outputs"), std::string::npos)
      << resumed.output;
  EXPECT_EQ(WithoutColumn(ReadFile(dir / "part/summary.csv"), "time_ms"),
            WithoutColumn(ReadFile(dir / "whole/summary.csv"), "time_ms"));
  for (int i = 1; i <= 24; ++i) {
    char name[16];
    std::snprintf(name, sizeof name, "T%02d", i);
    EXPECT_EQ(ReadFile(dir / ("part/" + std::string(name) + "/coefficients.yaml")),
              ReadFile(dir / ("whole/" + std::string(name) + "/coefficients.yaml"))) << name;
  }
}

TEST(Batch, ShardsCoverEveryDatasetOnceAndMergeToTheWhole) {
  TempDir dir("batch-shards");
  WriteFleet(dir, 7);
  WriteFile(dir / "batch.yaml", "base: fit.yaml\ndatasets: {glob: fleet/*.csv}\n");
  ASSERT_EQ(RunIncal("batch batch.yaml --out whole --quiet", dir.path().string()).exit_code, 0);
  std::multiset<std::string> seen;
  for (int k = 0; k < 3; ++k) {
    const std::string out = "shard" + std::to_string(k);
    // Shard 1 comes from Slurm's variables, the others from --shard.
    const auto r = k == 1 ? RunIncal("batch batch.yaml --out " + out + " --quiet", dir.path().string(),
                                     "SLURM_ARRAY_TASK_ID=1 SLURM_ARRAY_TASK_COUNT=3")
                          : RunIncal("batch batch.yaml --out " + out + " --quiet --shard " + std::to_string(k) + "/3",
                                     dir.path().string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const std::string summary = ReadFile(dir / (out + "/summary.shard-" + std::to_string(k) + "-of-3.csv"));
    ASSERT_FALSE(summary.empty()) << out;
    for (const auto& e : fs::directory_iterator(dir / out))
      if (e.is_directory() && e.path().filename() != ".incal-batch") seen.insert(e.path().filename().string());
  }
  EXPECT_EQ(seen.size(), 7u);
  EXPECT_EQ(std::set<std::string>(seen.begin(), seen.end()).size(), 7u) << "each dataset exactly once";
  const auto merged = RunIncal("batch --merge shard0 shard1 shard2 --out merged", dir.path().string());
  ASSERT_EQ(merged.exit_code, 0) << merged.output;
  EXPECT_EQ(WithoutColumn(ReadFile(dir / "merged/summary.csv"), "time_ms"),
            WithoutColumn(ReadFile(dir / "whole/summary.csv"), "time_ms"));
  const auto partial = RunIncal("batch --merge shard0 shard2 --out merged2", dir.path().string());
  EXPECT_EQ(partial.exit_code, 2);
  EXPECT_NE(partial.output.find("have no record"), std::string::npos) << partial.output;
}

TEST(Batch, TheCommittedFleetNamesItsOddTool) {
  TempDir dir("batch-fleet");
  const auto r = RunIncal("batch '" INCAL_SOURCE_DIR "/configs/batch.yaml' --out '" + (dir / "out") + "' --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string outliers = ReadFile(dir / "out/outliers.csv");
  // Largest |z| first: MWD-106's magnetometer x bias was set to 900 nT.
  const std::string first = outliers.substr(outliers.find('\n') + 1, outliers.find('\n', outliers.find('\n') + 1) - outliers.find('\n') - 1);
  EXPECT_EQ(first.rfind("B_Bx,", 0), 0u) << outliers;
  EXPECT_NE(first.find("MWD-106"), std::string::npos) << outliers;
}

TEST(Batch, AFailedFinalSyncIsAnOutputErrorAndNoSummary) {
  // The batch's first fsync-class call is its final syncfs (the sets are
  // written without fsyncs): failing it must fail the batch before a
  // summary vouches for outputs that may not be on disk.
  TempDir dir("batch-sync-fails");
  WriteFleet(dir, 3);
  WriteFile(dir / "batch.yaml", "base: fit.yaml\ndatasets: {glob: fleet/*.csv}\n");
  const auto r = RunIncal("batch batch.yaml --out out --quiet", dir.path().string(), "INCAL_FAULT_INJECT=fsync:1:fail");
  EXPECT_EQ(r.exit_code, kExitOutput) << r.output;
  EXPECT_NE(r.output.find("cannot sync the outputs to disk"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out/summary.csv"));
  // Without the fault the same batch completes, resuming the three sets.
  const auto again = RunIncal("batch batch.yaml --out out --quiet", dir.path().string());
  EXPECT_EQ(again.exit_code, 0) << again.output;
  EXPECT_TRUE(fs::exists(dir / "out/summary.csv"));
}

TEST(Batch, DatasetFileNamesAreNamesNotYaml) {
  // A glob's file names reach dataset.path as text: " #" would start a YAML
  // comment and ": " a mapping.
  TempDir dir("batch-names");
  WriteFleet(dir, 2);
  fs::rename(dir / "fleet/T01.csv", dir / "fleet/tool #3.csv");
  fs::rename(dir / "fleet/T02.csv", dir / "fleet/a: b.csv");
  WriteFile(dir / "batch.yaml", "base: fit.yaml\ndatasets: {glob: fleet/*.csv}\n");
  const auto r = RunIncal("batch batch.yaml --out out --quiet", dir.path().string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  for (const char* name : {"tool #3", "a: b"}) {
    std::string why;
    EXPECT_TRUE(VerifyOutputSet(dir / (std::string("out/") + name), &why)) << name << ": " << why;
  }
}

TEST(Batch, DurableRunsEqualDeferredOnes) {
  // --durable syncs every set as it is written (no background or final
  // syncfs); the sets and the summary are the same as a deferred run's.
  TempDir dir("batch-durable");
  WriteFleet(dir, 3);
  WriteFile(dir / "batch.yaml", "base: fit.yaml\ndatasets: {glob: fleet/*.csv}\n");
  const auto deferred = RunIncal("batch batch.yaml --out a --quiet", dir.path().string());
  const auto durable = RunIncal("batch batch.yaml --out b --quiet --durable", dir.path().string());
  ASSERT_EQ(deferred.exit_code, 0) << deferred.output;
  ASSERT_EQ(durable.exit_code, 0) << durable.output;
  for (const char* name : {"T01", "T02", "T03"}) {
    std::string why;
    EXPECT_TRUE(VerifyOutputSet(dir / (std::string("b/") + name), &why)) << name << ": " << why;
    EXPECT_EQ(ReadFile(dir / (std::string("a/") + name + "/stations.csv")),
              ReadFile(dir / (std::string("b/") + name + "/stations.csv")));
  }
  EXPECT_EQ(WithoutColumn(ReadFile(dir / "a/summary.csv"), "time_ms"),
            WithoutColumn(ReadFile(dir / "b/summary.csv"), "time_ms"));
}

// Every field of two records but when each was made.
void ExpectSameRecord(const CalibrationRecord& a, const CalibrationRecord& b) {
  const std::string* texts_a[] = {&a.manifest_sha256, &a.serial,        &a.tool_type,     &a.operator_name,
                                  &a.stand,           &a.calibrated_at, &a.incal_version, &a.model,
                                  &a.solver,          &a.objective,     &a.status,        &a.output_dir,
                                  &a.validation_split, &a.certificate};
  const std::string* texts_b[] = {&b.manifest_sha256, &b.serial,        &b.tool_type,     &b.operator_name,
                                  &b.stand,           &b.calibrated_at, &b.incal_version, &b.model,
                                  &b.solver,          &b.objective,     &b.status,        &b.output_dir,
                                  &b.validation_split, &b.certificate};
  for (size_t i = 0; i < std::size(texts_a); ++i) EXPECT_EQ(*texts_a[i], *texts_b[i]) << "text field " << i;
  const std::optional<double>* numbers_a[] = {&a.dev_rms, &a.rb_rms, &a.azim_rms, &a.dev_max, &a.rb_max, &a.azim_max,
                                              &a.qc_gravity_rms, &a.qc_field_rms_nT, &a.qc_dip_rms_deg,
                                              &a.reference_gravity, &a.reference_field_nT};
  const std::optional<double>* numbers_b[] = {&b.dev_rms, &b.rb_rms, &b.azim_rms, &b.dev_max, &b.rb_max, &b.azim_max,
                                              &b.qc_gravity_rms, &b.qc_field_rms_nT, &b.qc_dip_rms_deg,
                                              &b.reference_gravity, &b.reference_field_nT};
  for (size_t i = 0; i < std::size(numbers_a); ++i) {
    ASSERT_TRUE(numbers_a[i]->has_value()) << "number field " << i;
    EXPECT_EQ(*numbers_a[i], *numbers_b[i]) << "number field " << i;  // exactly: as the files print them
  }
  ASSERT_EQ(a.coefficients.size(), b.coefficients.size());
  for (size_t k = 0; k < a.coefficients.size(); ++k) {
    const RecordedCoefficient &x = a.coefficients[k], &y = b.coefficients[k];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.value, y.value) << x.name;
    EXPECT_EQ(x.sigma, y.sigma) << x.name;
    EXPECT_EQ(x.unit, y.unit) << x.name;
    EXPECT_EQ(x.kind, y.kind) << x.name;
  }
}

TEST(Batch, RecordsEachSetOnceAndAsImportReadsIt) {
  // A batch records what it fits from memory (RecordOfFit) and what it
  // resumes from the files: the two must be the same record, and a set
  // already imported is not recorded again.
  TempDir dir("batch-record");
  WriteFleet(dir, 3);
  WriteFile(dir / "batch.yaml", "base: fit.yaml\ndatasets: {glob: fleet/*.csv}\n");
  ASSERT_EQ(RunIncal("batch batch.yaml --out out --quiet", dir.path().string()).exit_code, 0);
  const auto imported = RunIncal("history import h.db out/T01 out/T02 out/T03", dir.path().string());
  EXPECT_NE(imported.output.find("recorded 3 calibration(s)"), std::string::npos) << imported.output;
  const auto resumed = RunIncal("batch batch.yaml --out out --quiet --record h.db", dir.path().string());
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  const std::string db = (dir.path() / "h.db").string();
  EXPECT_EQ(HistoryDb(db, HistoryDb::Mode::kRead).Calibrations().size(), 3u) << "a resumed set is recorded once";
  const auto fresh = RunIncal("batch batch.yaml --out fresh --quiet --record h.db --jobs 2", dir.path().string());
  ASSERT_EQ(fresh.exit_code, 0) << fresh.output;
  const std::vector<CalibrationRecord> all = HistoryDb(db, HistoryDb::Mode::kRead).Calibrations();
  ASSERT_EQ(all.size(), 6u);
  for (const char* name : {"T01", "T02", "T03"}) {
    SCOPED_TRACE(name);
    const CalibrationRecord from_files = ReadCalibrationRecord(dir / (std::string("fresh/") + name));
    const CalibrationRecord* from_memory = nullptr;
    for (const auto& r : all)
      if (r.manifest_sha256 == from_files.manifest_sha256) from_memory = &r;
    ASSERT_NE(from_memory, nullptr) << "the batch's record names the set's manifest";
    ExpectSameRecord(*from_memory, from_files);
    EXPECT_EQ(from_memory->config_sha256.size(), 64u);
    EXPECT_EQ(from_memory->data_sha256, Sha256Hex(ReadFile(dir / (std::string("fleet/") + name + ".csv"))));
  }
  const auto again = RunIncal("history import h.db fresh/T01", dir.path().string());
  EXPECT_NE(again.output.find("recorded 0 calibration(s) in h.db; 1 already recorded"), std::string::npos)
      << again.output;
}

TEST(Batch, ConfigErrorsNameTheKey) {
  TempDir dir("batch-errors");
  WriteFleet(dir, 1);
  const struct {
    const char* yaml;
    const char* manifest;
    const char* expect;
  } cases[] = {
      {"base: fit.yaml\ndatasets: {glob: nothing/*.csv}\n", "", "matches no files"},
      {"base: fit.yaml\ndatasets: {glob: fleet/*.csv}\nouput: {dir: x}\n", "", "ouput"},
      {"base: fit.yaml\ndatasets: {manifest: m.csv}\n", "path,colour\nfleet/T01.csv,red\n", "column 'colour'"},
      {"base: fit.yaml\ndatasets: {manifest: m.csv}\n", "serial\nX\n", "no 'path' column"},
      {"base: fit.yaml\ndatasets: {list: [fleet/T01.csv, other/T01.csv]}\n", "", "would both write to the folder 'T01'"},
      {"base: fit.yaml\ndatasets: {glob: fleet/*.csv, list: [a.csv]}\n", "", "exactly one of"},
      // Manifests: a column twice, or two columns for one key (serial is tool.serial), used one
      // value in summary.csv and another in coefficients.yaml.
      {"base: fit.yaml\ndatasets: {manifest: m.csv}\n", "path,gravity,gravity\nfleet/T01.csv,1,1.1\n",
       "columns 'gravity' and 'gravity' both set reference.gravity (a duplicated column)"},
      {"base: fit.yaml\ndatasets: {manifest: m.csv}\n", "path,serial,tool.serial\nfleet/T01.csv,A,B\n",
       "columns 'serial' and 'tool.serial' both set tool.serial"},
      // "..csv" names the output folder itself, "...csv" its parent.
      {"base: fit.yaml\ndatasets: {list: [fleet/..csv]}\n", "", "must not begin with a dot"},
      {"base: fit.yaml\ndatasets: {list: [fleet/...csv]}\n", "", "must not begin with a dot"},
  };
  for (const auto& c : cases) {
    WriteFile(dir / "batch.yaml", c.yaml);
    WriteFile(dir / "m.csv", c.manifest);
    const auto r = RunIncal("batch batch.yaml --out out", dir.path().string());
    EXPECT_EQ(r.exit_code, 2) << c.yaml << r.output;
    EXPECT_NE(r.output.find(c.expect), std::string::npos) << c.yaml << r.output;
  }
  WriteFile(dir / "batch.yaml", "base: fit.yaml\ndatasets: {glob: fleet/*.csv}\n");
  EXPECT_EQ(RunIncal("batch batch.yaml --out out --shard 3/3", dir.path().string()).exit_code, 2);
  EXPECT_EQ(RunIncal("batch batch.yaml --out out", dir.path().string(), "JOB_COMPLETION_INDEX=0").exit_code, 2)
      << "an indexed job needs --shard-count";
}

// An output folder incal cannot write is exit 6 naming it, before any fit:
// it was exit 5, "internal error: filesystem error". As root, permissions
// are tried as the user nobody.
TEST(Batch, OutputFoldersItCannotWriteAreExit6NamingThem) {
  TempDir dir("batch-unwritable");
  WriteFleet(dir, 2);
  WriteFile(dir / "batch.yaml", "base: fit.yaml\ndatasets: {glob: fleet/*.csv}\n");
  fs::permissions(dir.path(), fs::perms::all);  // nobody may reach it
  const std::string as_user = ::geteuid() == 0 ? "setpriv --reuid=65534 --regid=65534 --clear-groups " : "";
  auto batch = [&](const std::string& args) {
    const std::string log = dir / "log.txt";
    const int status = std::system(("cd '" + dir.path().string() + "' && " + as_user + "'" INCAL_CLI_PATH "' batch " +
                                    "batch.yaml --quiet " + args + " > '" + log + "' 2>&1").c_str());
    return std::make_pair(WIFEXITED(status) ? WEXITSTATUS(status) : -1, ReadFile(log));
  };
  WriteFile(dir / "afile", "");
  auto [code, output] = batch("--out afile");
  EXPECT_EQ(code, 6) << output;
  EXPECT_NE(output.find("afile: the output folder is a file"), std::string::npos) << output;
  EXPECT_EQ(output.find("internal error"), std::string::npos) << output;

  fs::create_directories(dir / "readonly");
  fs::permissions(dir / "readonly", fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                                        fs::perms::group_exec | fs::perms::others_read | fs::perms::others_exec);
  for (const char* extra : {"", " --force"}) {
    std::tie(code, output) = batch(std::string("--out readonly") + extra);
    EXPECT_EQ(code, 6) << output;
    EXPECT_NE(output.find("readonly: cannot write into the output folder"), std::string::npos) << output;
  }
  std::tie(code, output) = batch("--out readonly/sub");
  EXPECT_EQ(code, 6) << output;
  EXPECT_NE(output.find("readonly/sub: cannot create the output folder"), std::string::npos) << output;

  // A complete batch made read-only: resuming it cannot write its summary.
  ASSERT_EQ(RunIncal("batch batch.yaml --quiet --out done", dir.path().string()).exit_code, 0);
  for (const auto& e : fs::recursive_directory_iterator(dir / "done"))
    fs::permissions(e.path(), fs::perms::owner_write | fs::perms::group_write | fs::perms::others_write,
                    fs::perm_options::remove);
  fs::permissions(dir / "done", fs::perms::owner_write | fs::perms::group_write | fs::perms::others_write,
                  fs::perm_options::remove);
  std::tie(code, output) = batch("--out done");
  EXPECT_EQ(code, 6) << output;
  EXPECT_NE(output.find("done: cannot write into the output folder"), std::string::npos) << output;
  fs::permissions(dir / "done", fs::perms::owner_all, fs::perm_options::add);
}

// A record vouches for a set only while what it was made from is the same:
// the base config, the dataset and the plugins. A rerun after an edit
// "resumed" every set and reported the old coefficients with exit 0.
TEST(Batch, ARecordVouchesForASetOnlyWhileItsInputsAreUnchanged) {
  TempDir dir("batch-inputs");
  WriteFleet(dir, 3);
  WriteFile(dir / "batch.yaml", "base: fit.yaml\ndatasets: {glob: fleet/*.csv}\noutput: {dir: out}\n");
  ASSERT_EQ(RunIncal("batch batch.yaml --quiet", dir.path().string()).exit_code, 0);
  auto resumed = RunIncal("batch batch.yaml --quiet", dir.path().string());
  EXPECT_NE(resumed.output.find("3 datasets: 0 fitted, 3 resumed"), std::string::npos) << resumed.output;

  // Another model in the base config: every set is fitted again, with its coefficients.
  std::string fit = ReadFile(dir / "fit.yaml");
  fit.replace(fit.find("plugin: linear21"), 16, "plugin: full-matrix");
  WriteFile(dir / "fit.yaml", fit);
  const auto changed = RunIncal("batch batch.yaml --quiet", dir.path().string());
  ASSERT_EQ(changed.exit_code, 0) << changed.output;
  EXPECT_NE(changed.output.find("3 datasets: 3 fitted, 0 resumed"), std::string::npos) << changed.output;
  EXPECT_NE(changed.output.find("fitted again: T01: the base config or the dataset's manifest settings changed"),
            std::string::npos) << changed.output;
  EXPECT_NE(ReadFile(dir / "out/T01/coefficients.yaml").find("plugin: full-matrix"), std::string::npos);
  const std::string summary = ReadFile(dir / "out/summary.json");
  EXPECT_NE(summary.find("\"refit_reason\": \"the base config"), std::string::npos) << summary.substr(0, 2000);

  // One dataset edited: that one alone.
  std::string t2 = ReadFile(dir / "fleet/T02.csv");
  t2.insert(t2.find('\n') + 1, "# an edit\n");
  WriteFile(dir / "fleet/T02.csv", t2);
  const auto edited = RunIncal("batch batch.yaml --quiet", dir.path().string());
  EXPECT_NE(edited.output.find("3 datasets: 1 fitted, 2 resumed"), std::string::npos) << edited.output;
  EXPECT_NE(edited.output.find("fitted again: T02: the dataset changed"), std::string::npos) << edited.output;

  // A record of an incal that did not hash its inputs vouches for nothing.
  std::string record = ReadFile(dir / "out/.incal-batch/rows/T03.json");
  record.erase(record.find(", \"base_sha256\""), record.find(", \"val_rms") - record.find(", \"base_sha256\""));
  WriteFile(dir / "out/.incal-batch/rows/T03.json", record);
  const auto old = RunIncal("batch batch.yaml --quiet", dir.path().string());
  EXPECT_NE(old.output.find("fitted again: T03: its record was made by an incal that did not record its inputs"),
            std::string::npos) << old.output;
}

// Shards merge only when they were made with one base config: linear21 and
// full-matrix shards were merged into one summary.
TEST(Batch, MergeRefusesShardsMadeWithDifferentConfigs) {
  TempDir dir("batch-merge-configs");
  WriteFleet(dir, 4);
  WriteFile(dir / "batch.yaml", "base: fit.yaml\ndatasets: {glob: fleet/*.csv}\n");
  ASSERT_EQ(RunIncal("batch batch.yaml --quiet --out s0 --shard 0/2", dir.path().string()).exit_code, 0);
  std::string fit = ReadFile(dir / "fit.yaml");
  fit.replace(fit.find("plugin: linear21"), 16, "plugin: full-matrix");
  WriteFile(dir / "fit.yaml", fit);
  ASSERT_EQ(RunIncal("batch batch.yaml --quiet --out s1 --shard 1/2", dir.path().string()).exit_code, 0);
  const auto merged = RunIncal("batch --merge s0 s1 --out all", dir.path().string());
  EXPECT_EQ(merged.exit_code, 2) << merged.output;
  EXPECT_NE(merged.output.find("was made with another base config"), std::string::npos) << merged.output;
  EXPECT_FALSE(fs::exists(dir / "all/summary.csv"));
}

// A manifest saved with a UTF-8 byte order mark (as spreadsheets do) is read
// like a dataset CSV with one: the mark is not part of the first column's name.
TEST(Batch, AManifestWithAByteOrderMarkIsRead) {
  TempDir dir("batch-bom");
  WriteFleet(dir, 2);
  WriteFile(dir / "m.csv", "\xEF\xBB\xBFpath,serial\nfleet/T01.csv,A\nfleet/T02.csv,B\n");
  WriteFile(dir / "batch.yaml", "base: fit.yaml\ndatasets: {manifest: m.csv}\n");
  const auto r = RunIncal("batch batch.yaml --quiet --out out", dir.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(ReadFile(dir / "out/summary.csv").find(",T02,B,"), std::string::npos);
}

}  // namespace
}  // namespace incal

namespace incal {
namespace {

// With a certificate in the base config every tool gets its own, and the
// summary says which tools pass and what failed: the fleet pass table.
TEST(Batch, EveryToolGetsItsCertificateAndTheSummaryItsVerdict) {
  TempDir dir("batch-certificate");
  WriteFleet(dir, 2);
  ::setenv("INCAL_CHROMIUM", "", 1);  // no PDFs: their Chromium runs are not what this tests
  // ISCWSA MWD with MBX held to a tolerance no tool meets.
  std::string strict = ReadFile(INCAL_SOURCE_DIR "/configs/toolcodes/iscwsa-mwd-rev5.yaml");
  strict.replace(strict.find("MBX: {sigma: 70, unit: nT}"), 26, "MBX: {sigma: 70, tolerance: 0.01}");
  WriteFile(dir / "strict.yaml", strict);
  WriteFile(dir / "fit.yaml", ReadFile(dir / "fit.yaml") + "certificate: {toolcode: strict.yaml}\n");
  WriteFile(dir / "batch.yaml", "base: fit.yaml\ndatasets: {glob: fleet/T*.csv}\noutput: {dir: out}\n");
  const auto failed = RunIncal("batch batch.yaml --jobs 2 --quiet", dir.path().string());
  EXPECT_EQ(failed.exit_code, 1) << failed.output;
  const std::string summary = ReadFile(dir / "out/summary.csv");
  EXPECT_NE(summary.find(",certificate,certificate_failed,"), std::string::npos) << summary;
  for (const char* tool : {"T01", "T02"}) {
    EXPECT_NE(ReadFile(dir / ("out/" + std::string(tool) + "/certificate.json")).find("\"verdict\": \"fail\""),
              std::string::npos);
    EXPECT_TRUE(fs::exists(dir / ("out/" + std::string(tool) + "/certificate.html")));
    EXPECT_FALSE(fs::exists(dir / ("out/" + std::string(tool) + "/certificate.pdf")));
  }
  EXPECT_NE(summary.find(",7,"), std::string::npos) << "a tool failing its certificate exits 7, as incal fit would";
  EXPECT_NE(summary.find(",fail,MBX,"), std::string::npos) << summary;
  EXPECT_NE(ReadFile(dir / "out/summary.json").find("\"certificate_failed\": \"MBX\""), std::string::npos)
      << ReadFile(dir / "out/summary.json");

  WriteFile(dir / "fit.yaml", test::ReadFile(dir / "fit.yaml").substr(0, ReadFile(dir / "fit.yaml").find("certificate:")) +
                                  "certificate: {toolcode: '" INCAL_SOURCE_DIR "/configs/toolcodes/iscwsa-mwd-rev5.yaml'}\n");
  const auto passed = RunIncal("batch batch.yaml --jobs 2 --quiet --force", dir.path().string());
  EXPECT_EQ(passed.exit_code, 0) << passed.output;
  const std::string again = ReadFile(dir / "out/summary.csv");
  EXPECT_EQ(again.find(",fail,"), std::string::npos) << again;
  EXPECT_NE(again.find(",pass,"), std::string::npos) << again;
  ::unsetenv("INCAL_CHROMIUM");
}

}  // namespace
}  // namespace incal
