// incal apply streams its data in blocks: the same rows as a fit's
// stations.csv across block boundaries, constant memory, and a data error in
// a late block leaves no output file behind.
#include <filesystem>

#include <gtest/gtest.h>

#include "jobs/apply.h"
#include "jobs/simulate.h"
#include "outputs/fit_outputs.h"
#include "test_support.h"

namespace incal {
namespace {

using test::ReadFile;
using test::RunIncal;
using test::TempDir;
using test::WriteFile;

// A fitted stand in dir (data/stand.csv, out/ from `incal fit`).
void FitStand(const TempDir& dir, long stations) {
  SimulationConfig sim = test::StandConfig("linear21", {}, 31);
  sim.schedule.kind = ScheduleKind::kRandom;
  sim.schedule.count = stations;
  sim.output_dir = dir / "data";
  WriteSimulation(sim, Simulate(sim, test::BuildPlugins()));
  WriteFile(dir / "fit.yaml", test::kStandFitConfig);
  ASSERT_EQ(RunIncal("fit fit.yaml --quiet", dir.path().string()).exit_code, 0);
}

TEST(ApplyStream, BlocksJoinIntoTheSameRowsAsInMemory) {
  TempDir dir("apply-blocks");
  FitStand(dir, 50);
  const ApplyResult whole = Apply(dir / "out/coefficients.yaml", dir / "data/stand.csv", test::BuildPlugins());
  const std::string expected = StationsCsv(*whole.data, whole.stations, nullptr);
  for (int threads : {1, 2, 3})
  for (size_t block : {1, 7, 49, 50, 51, 1000}) {
    std::string streamed;
    const ApplySummary s = ApplyStreaming(dir / "out/coefficients.yaml", dir / "data/stand.csv", test::BuildPlugins(),
                                          false, [&](const std::string& t) { streamed += t; }, block, threads);
    EXPECT_EQ(streamed, expected) << "blocks of " << block << " on " << threads << " threads";
    EXPECT_EQ(s.rows, 50u);
    const AngleErrorStats all = SummariseErrors(whole.stations.errors, true);
    EXPECT_EQ(s.errors.azi.rms, all.azi.rms);
    EXPECT_EQ(s.errors.tf.n, all.tf.n);
  }
}

// More rows than two default blocks: the command's output equals the fit's
// stations.csv in apply's layout, byte for byte.
TEST(ApplyStream, LargeFileEqualsTheFitsStations) {
  TempDir dir("apply-large");
  FitStand(dir, 40000);
  const auto r = RunIncal("apply --coefficients out/coefficients.yaml --data data/stand.csv --out applied.csv",
                          dir.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(ReadFile(dir / "applied.csv"), test::FitCsvAsApplyCsv(ReadFile(dir / "out/stations.csv")));
}

TEST(ApplyStream, AnErrorInALateBlockLeavesNoOutput) {
  TempDir dir("apply-late-error");
  FitStand(dir, 40000);
  std::string csv = ReadFile(dir / "data/stand.csv");
  size_t pos = 0;
  for (int line = 0; line < 35000; ++line) pos = csv.find('\n', pos) + 1;
  csv.replace(csv.find(',', csv.find(',', pos) + 1) + 1, 0, "x");  // the 35000th row (line 35001) gets tf "x..."
  WriteFile(dir / "bad.csv", csv);
  WriteFile(dir / "applied.csv", "the previous file\n");
  for (const char* jobs : {"1", "2", "3"}) {  // the error is the same whichever worker read the block
    const auto r = RunIncal("apply --coefficients out/coefficients.yaml --data bad.csv --out applied.csv --jobs " +
                                std::string(jobs),
                            dir.path().string());
    EXPECT_EQ(r.exit_code, 3) << r.output;
    EXPECT_NE(r.output.find("bad.csv:35001"), std::string::npos) << r.output;
    EXPECT_EQ(ReadFile(dir / "applied.csv"), "the previous file\n") << "the previous output is untouched";
    for (const auto& f : dir.Files()) EXPECT_EQ(f.find("incal-new"), std::string::npos) << f << " left behind";
  }
}

}  // namespace
}  // namespace incal
