// incal batch: failures isolated, outputs equal plain fits, SIGINT and
// resume, shards and merge, Slurm variables, fleet outliers, config errors.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <set>
#include <sstream>
#include <thread>

#include "incal/batch.h"
#include "incal/errors.h"
#include "incal/output_set.h"
#include "incal/simulate.h"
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
  WriteFile(dir / "manifest.csv", "path,serial,solver.options.max_iterations\n"
                                  "fleet/T01.csv,SN-1,\nfleet/T02.csv,SN-2,\nfleet/T03.csv,SN-3,\n"
                                  "fleet/T04.csv,SN-4,\nfleet/T05.csv,SN-5,\nfleet/T06.csv,SN-6,1\n");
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

}  // namespace
}  // namespace incal
