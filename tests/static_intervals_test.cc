// dataset.static: still intervals found in a time series.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "base/errors.h"
#include "fit/fit.h"
#include "fit/static_fit.h"
#include "outputs/fit_outputs.h"
#include "test_support.h"

namespace incal {
namespace {

const PluginRegistry& Plugins() { return test::BuildPlugins(); }

struct Series {
  std::string csv;
  std::vector<std::pair<double, double>> still;  // true still periods, seconds
};

// Still poses (the simulator's raw readings of random attitudes) joined by
// motions: a straight move between the poses plus a wobble, at 100 Hz, with
// per-sample noise of 2 counts.
Series MakeSeries(size_t poses, unsigned seed) {
  SimulationConfig sc = test::StandConfig("linear21", {}, seed);
  sc.schedule.kind = ScheduleKind::kRandom;
  sc.schedule.count = static_cast<long>(poses);
  const Simulation sim = Simulate(sc, Plugins());
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 2.0);
  std::uniform_real_distribution<double> still_s(3.0, 6.0), move_s(1.0, 2.0);
  Series s;
  s.csv = "t,gx,gy,gz\n";
  double t = 0;
  char buf[160];
  auto sample = [&](const double* g) {
    std::snprintf(buf, sizeof buf, "%.3f,%.3f,%.3f,%.3f\n", t, g[0] + noise(rng), g[1] + noise(rng), g[2] + noise(rng));
    s.csv += buf;
    t += 0.01;
  };
  for (size_t p = 0; p < poses; ++p) {
    const double* g = &sim.data.raw_g[3 * p];
    const double start = t;
    for (double end = t + still_s(rng); t < end;) sample(g);
    s.still.emplace_back(start, t - 0.01);
    if (p + 1 == poses) break;
    const double* next = &sim.data.raw_g[3 * (p + 1)];
    const double d = move_s(rng);
    for (double u0 = t; t < u0 + d;) {
      const double u = (t - u0) / d, w = 3000 * std::sin(3.14159265358979 * u);
      const double m[3] = {g[0] + u * (next[0] - g[0]) + w, g[1] + u * (next[1] - g[1]) - w, g[2] + u * (next[2] - g[2])};
      sample(m);
    }
  }
  return s;
}

Dataset ReadSeries(const std::string& path) {
  DatasetSpec spec;
  spec.path = path;
  return ReadDataset(spec, DatasetRequirements{});
}

FitConfig SeriesConfig(const std::string& path) {
  FitConfig fc;
  fc.config_path = "(test)";
  fc.dataset.path = path;
  fc.model.plugin = "linear21";
  fc.solver.plugin = "gauss-newton";
  fc.objective.kind = ObjectiveKind::kInvariant;
  fc.static_intervals.enabled = true;
  return fc;
}

TEST(StaticIntervals, FindsEveryStillPeriodAndNoneSpansAMotion) {
  test::TempDir dir("static");
  const Series s = MakeSeries(30, 7);
  test::WriteFile(dir / "series.csv", s.csv);
  const FitResult r = FitTimeSeries(SeriesConfig(dir / "series.csv"), Plugins(),
                                    ReadSeries(dir / "series.csv"));
  ASSERT_EQ(r.status, FitStatus::kConverged) << r.status_message;
  ASSERT_TRUE(r.static_detection);
  const StaticDetection& d = *r.static_detection;
  EXPECT_TRUE(d.automatic);
  EXPECT_EQ(d.window, 101u);
  ASSERT_EQ(d.intervals.size(), s.still.size());
  for (size_t k = 0; k < s.still.size(); ++k) {
    const StaticInterval& iv = d.intervals[k];
    // Inside its still period (a window's half-width of margin is lost at each end, never gained).
    EXPECT_GE(iv.t_start, s.still[k].first - 1e-9) << k;
    EXPECT_LE(iv.t_end, s.still[k].second + 1e-9) << k;
    EXPECT_GE(iv.t_end - iv.t_start, s.still[k].second - s.still[k].first - 1.05) << k;
  }
  // Every candidate threshold is reported with its normalised cost.
  EXPECT_EQ(d.candidates.size(), 9u);
  // Interval means: 2 counts per sample over >= 200 samples per mean.
  EXPECT_EQ(r.prepared.fit_stations, 30u);
  // The stations of the written outputs are the intervals, listed in intervals.csv.
  WriteFitOutputs(r, dir / "out");
  const std::string csv = test::ReadFile(dir / "out/intervals.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "interval,start_s,end_s,samples,first_line,last_line,max_variance");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 31);
  EXPECT_NE(test::ReadFile(dir / "out/report.json").find("\"static\""), std::string::npos);
}

TEST(StaticIntervals, TooFewIntervalsSaysHowManyAndTheMinimum) {
  test::TempDir dir("static-few");
  const Series s = MakeSeries(5, 9);
  test::WriteFile(dir / "series.csv", s.csv);
  try {
    FitTimeSeries(SeriesConfig(dir / "series.csv"), Plugins(), ReadSeries(dir / "series.csv"));
    FAIL() << "expected a DataError";
  } catch (const DataError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("found 5 still interval(s)"), std::string::npos) << m;
    EXPECT_NE(m.find("at least 12 are needed (dataset.static.min_intervals)"), std::string::npos) << m;
  }
}

TEST(StaticIntervals, TimeThatDoesNotIncreaseNamesTheLine) {
  test::TempDir dir("static-time");
  test::WriteFile(dir / "series.csv", "t,gx,gy,gz\n0,1,2,3\n0.01,1,2,3\n0.01,1,2,3\n0.03,1,2,3\n");
  try {
    FitTimeSeries(SeriesConfig(dir / "series.csv"), Plugins(), ReadSeries(dir / "series.csv"));
    FAIL() << "expected a DataError";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("series.csv:4: column 't': time 0.01 does not increase"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace incal
