// incal design: the shipped design meets its target with fewer positions
// than the benchmark's sparse stand; fits of tools simulated at a designed
// schedule scatter as predicted; the schedule runs as simulate's and
// compare's; the route; bad input.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include "base/errors.h"
#include "base/json_reader.h"
#include "data/dataset.h"
#include "fit/fit.h"
#include "jobs/compare_config.h"
#include "jobs/design.h"
#include "jobs/design_outputs.h"
#include "jobs/simulate.h"
#include "jobs/stand_route.h"
#include "test_support.h"

namespace incal {
namespace {

using test::BuildPlugins;
using test::ReadFile;
using test::RunIncal;
using test::TempDir;
using test::WriteFile;

const std::string kShipped = INCAL_SOURCE_DIR "/configs/design.yaml";

// The benchmark's sparse stand (benchmarks/suite.yaml): inclinations 30, 90,
// 150 x toolfaces 0, 90, 180, 270 at azimuth 45, twice each.
std::string SparseStandCsv() {
  std::string s = "station,inc,tf,azi\n";
  int k = 0;
  for (int r = 0; r < 2; ++r)
    for (int inc : {30, 90, 150})
      for (int tf : {0, 90, 180, 270}) s += "S" + std::to_string(++k) + "," + std::to_string(inc) + "," + std::to_string(tf) + ",45\n";
  return s;
}

TEST(Design, TheShippedDesignMeetsTheWeakLimitsWithTheFewestPositionsTheRedundancyAllows) {
  const DesignConfig c = LoadDesignConfig(kShipped);
  ASSERT_EQ(c.candidates.size(), 37u * 8u * 4u);
  const Design d = RunDesign(c, BuildPlugins());
  ASSERT_TRUE(d.prediction.determined);
  EXPECT_TRUE(d.gap.Met());
  // 21 free coefficients, 6 residuals per position, twice as many residuals
  // as coefficients: 7 positions at least.
  EXPECT_EQ(d.names.size(), 21u);
  EXPECT_EQ(d.min_positions, 7u);
  EXPECT_EQ(d.schedule.size(), d.min_positions);
  for (size_t i = 0; i < d.names.size(); ++i) EXPECT_LE(d.prediction.sigma[i], d.target_sigma[i]) << d.names[i];
  // The curve falls: the worst ratio never rises as the greedy adds positions.
  ASSERT_GE(d.curve.size(), 10u);
  for (size_t k = 1; k < d.curve.size(); ++k) EXPECT_LE(d.curve[k].gap.ratio, d.curve[k - 1].gap.ratio * (1 + 1e-9));
  // Each scheduled position is a candidate, once.
  std::set<size_t> seen(d.order.begin(), d.order.end());
  EXPECT_EQ(seen.size(), d.order.size());
  for (size_t k = 0; k < d.order.size(); ++k) {
    EXPECT_EQ(d.schedule[k].inc_deg, c.candidates[d.order[k]].inc_deg);
    EXPECT_EQ(d.schedule[k].azi_deg, c.candidates[d.order[k]].azi_deg);
  }
}

TEST(Design, TheDesignDoesNotDependOnJobs) {
  const DesignConfig c = LoadDesignConfig(kShipped, {"target.min_redundancy=4"});
  DesignOptions one, two;
  two.jobs = 2;
  const Design a = RunDesign(c, BuildPlugins(), one), b = RunDesign(c, BuildPlugins(), two);
  EXPECT_EQ(a.order, b.order);
  EXPECT_EQ(ScheduleCsv(a, c), ScheduleCsv(b, c));
  ASSERT_EQ(a.curve.size(), b.curve.size());
  for (size_t k = 0; k < a.curve.size(); ++k) EXPECT_EQ(a.curve[k].gap.ratio, b.curve[k].gap.ratio);
}

TEST(Design, NeedsNoMorePositionsThanTheBenchmarksSparseStand) {
  TempDir dir("design-sparse");
  WriteFile(dir / "sparse.csv", SparseStandCsv());
  // The sparse stand's model (linear21, default options) and its two readings per position.
  DesignConfig c = LoadDesignConfig(kShipped, {"model.options={}", "stand.repeat=2"});
  DesignOptions o;
  o.compare_path = dir / "sparse.csv";
  const Design d = RunDesign(c, BuildPlugins(), o);
  ASSERT_TRUE(d.compared && d.compared->prediction.determined);
  EXPECT_EQ(d.compared->positions, 24u);  // rows: 12 positions twice
  // The same target (the weak limits): the designed schedule needs 4 positions, the sparse stand has 12.
  EXPECT_TRUE(d.compared->gap.Met());
  EXPECT_LE(d.schedule.size(), 12u);
  // The sparse stand's own worst sigma/target is reached with at most its 12 positions.
  ASSERT_TRUE(d.compared->designed_for_worst);
  EXPECT_LE(*d.compared->designed_for_worst, 12u);
  // Every one of its 21 sigmas at once is reached too (docs/design.md: 13 positions, one more).
  ASSERT_TRUE(d.compared->designed_for_every);
  EXPECT_LE(*d.compared->designed_for_every, 14u);
}

// Tools simulated at the designed schedule (drawn truth, the config's noise)
// and fitted: the estimates scatter about the truth with the predicted
// covariance. Per tool d = (estimate - truth)^T C^-1 (estimate - truth) is
// chi-square with p degrees of freedom; the mean of d/p over n tools is 1
// with standard deviation sqrt(2/p/n). And the fits' own sigmas agree with
// the predicted ones: each reported variance estimates the predicted one
// with relative standard deviation sqrt(2/dof) per residual group.
TEST(Design, FitsAtTheDesignedScheduleScatterAsPredicted) {
  const DesignConfig c = LoadDesignConfig(kShipped, {"target.min_redundancy=6"});
  const Design d = RunDesign(c, BuildPlugins());
  const size_t p = d.names.size();
  ASSERT_EQ(d.schedule.size(), 21u);  // 6 x 21 / 6
  const Eigen::LLT<Eigen::MatrixXd> llt(d.prediction.covariance);
  constexpr int kTools = 40;
  double sum_d = 0;
  std::vector<double> reported_over_predicted(p, 0.0);
  std::vector<std::vector<double>> errors(p);
  for (int t = 0; t < kTools; ++t) {
    SimulationConfig s = test::StandConfig("linear21", c.fit.model.options, 1000 + t, c.noise_g, c.noise_b);
    s.reference = c.fit.reference;
    s.schedule.kind = ScheduleKind::kFile;
    s.schedule.positions = d.schedule;
    const Simulation sim = Simulate(s, BuildPlugins());
    FitConfig f = test::FitConfigFor(s);
    const FitResult r = Fit(f, BuildPlugins(), std::make_shared<Dataset>(sim.data));
    ASSERT_EQ(r.status, FitStatus::kConverged) << r.status_message;
    Eigen::VectorXd e(p);
    for (size_t j = 0; j < p; ++j) {
      const auto est = std::find_if(r.coefficients.begin(), r.coefficients.end(),
                                    [&](const CoefficientReport& x) { return x.name == d.names[j]; });
      const auto truth = std::find(sim.names.begin(), sim.names.end(), d.names[j]);
      ASSERT_TRUE(est != r.coefficients.end() && truth != sim.names.end() && est->sigma) << d.names[j];
      e[j] = est->value - sim.truth[truth - sim.names.begin()];
      errors[j].push_back(e[j]);
      reported_over_predicted[j] += std::pow(*est->sigma / d.prediction.sigma[j], 2) / kTools;
    }
    sum_d += e.dot(llt.solve(e)) / p;
  }
  const double mean_d = sum_d / kTools;
  std::printf("%d tools at the designed %zu positions: mean d/p %.3f (1 +- %.3f at 4 standard errors)\n", kTools,
              d.schedule.size(), mean_d, 4 * std::sqrt(2.0 / p / kTools));
  EXPECT_NEAR(mean_d, 1.0, 4 * std::sqrt(2.0 / p / kTools));
  // Per coefficient: the sample standard deviation over 40 tools is within
  // 4 of its own standard errors (1/sqrt(2(n-1)) relative) of the prediction.
  double lowest = 1e9, highest = 0;
  for (size_t j = 0; j < p; ++j) {
    double ss = 0;
    for (double v : errors[j]) ss += v * v;  // the truth is known: the mean is 0
    const double ratio = std::sqrt(ss / kTools) / d.prediction.sigma[j];
    lowest = std::min(lowest, ratio), highest = std::max(highest, ratio);
    EXPECT_NEAR(ratio, 1.0, 4 / std::sqrt(2.0 * kTools)) << d.names[j];
    // 21 positions x 3 residuals per triad, about 10 coefficients per triad:
    // >= 50 degrees of freedom per group, sqrt(2/50) relative per tool.
    EXPECT_NEAR(reported_over_predicted[j], 1.0, 4 * std::sqrt(2.0 / 50 / kTools)) << d.names[j];
  }
  std::printf("scatter / predicted sigma per coefficient: %.3f to %.3f\n", lowest, highest);
}

TEST(Design, TheScheduleRunsAsSimulatesAndComparesSchedule) {
  TempDir dir("design-schedule");
  const auto r = RunIncal("design '" + kShipped + "' --out '" + (dir / "design") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("designed: 7 positions"), std::string::npos) << r.output;
  for (const std::string& f : DesignOutputNames()) EXPECT_TRUE(std::filesystem::exists(dir / ("design/" + f))) << f;
  const auto quiet = RunIncal("design '" + kShipped + "' --quiet --out '" + (dir / "quiet") + "'");
  EXPECT_EQ(quiet.exit_code, 0);
  EXPECT_EQ(quiet.output, "");
  EXPECT_EQ(ReadFile(dir / "quiet/schedule.csv"), ReadFile(dir / "design/schedule.csv"));
  const JsonValue json = ParseJson(ReadFile(dir / "design/design.json"), "design.json");
  ASSERT_TRUE(json.Find("positions"));
  EXPECT_EQ(*json.Find("positions")->Number(), 7);
  EXPECT_TRUE(json.Find("meets_target")->boolean);
  EXPECT_EQ(json.Find("coefficients")->items.size(), 21u);
  // design.html: the three curves and the sigma/target bars.
  const std::string html = ReadFile(dir / "design/design.html");
  size_t plots = 0;
  for (size_t at = html.find("<svg"); at != std::string::npos; at = html.find("<svg", at + 1)) ++plots;
  EXPECT_EQ(plots, 4u);
  ASSERT_FALSE(json.Find("curve")->items.empty());
  EXPECT_EQ(json.Find("curve")->items[0].Find("sigma")->items.size(), 21u);

  DatasetSpec spec;
  spec.path = dir / "design/schedule.csv";
  DatasetRequirements need;
  need.angles = true;
  const Dataset schedule = ReadDataset(spec, need);
  ASSERT_EQ(schedule.size(), 7u);
  // compare's coverage.schedule takes it as it is.
  test::WriteStand(dir);
  WriteFile(dir / "compare.yaml", "base: fit.yaml\nvariants: [{name: linear21}]\n"
                                  "coverage: {schedule: design/schedule.csv}\noutput: {dir: cmp}\n");
  const CompareConfig cc = LoadCompareConfig(dir / "compare.yaml");
  ASSERT_EQ(cc.coverage.schedule.size(), 7u);
  EXPECT_EQ(cc.coverage.schedule[6].inc_deg, schedule.angles[6].inc_deg);

  WriteFile(dir / "sim.yaml", "output: {dir: sim}\nseed: 3\nreference: {gravity: 1.0, field_nT: 50000.0, dip_deg: 60.0}\n"
                              "model: {plugin: linear21}\nschedule: {kind: file, path: design/schedule.csv, repeat: 3}\n");
  const auto s = RunIncal("simulate sim.yaml", dir.path().string());
  ASSERT_EQ(s.exit_code, 0) << s.output;
  spec.path = dir / "sim/stand.csv";
  const Dataset stand = ReadDataset(spec, need);
  ASSERT_EQ(stand.size(), 21u);
  for (size_t i = 0; i < stand.size(); ++i) {
    EXPECT_EQ(stand.angles[i].inc_deg, schedule.angles[i % 7].inc_deg);
    EXPECT_EQ(stand.angles[i].tf_deg, schedule.angles[i % 7].tf_deg);
    EXPECT_EQ(stand.angles[i].azi_deg, schedule.angles[i % 7].azi_deg);
  }
}

TEST(Design, TheRouteChangesTheCostlyAxisLeast) {
  // Two azimuths x three inclinations x two toolfaces: the route changes
  // the azimuth, the costliest axis, once.
  std::vector<StandAngles> at;
  for (double azi : {90.0, 0.0})
    for (double tf : {180.0, 0.0})
      for (double inc : {150.0, 30.0, 90.0}) at.push_back({inc, tf, azi});
  AxisCosts costs;
  costs.azimuth = 10, costs.inclination = 2, costs.toolface = 1;
  const std::vector<size_t> order = RoutePositions(at, {}, costs);
  ASSERT_EQ(order.size(), at.size());
  int azimuth_changes = 0;
  for (size_t k = 1; k < order.size(); ++k) azimuth_changes += at[order[k]].azi_deg != at[order[k - 1]].azi_deg;
  EXPECT_EQ(azimuth_changes, 1);
  // Per azimuth, 6 positions are 5 moves, at least 2 of them changing the
  // inclination: the cheapest is 2 inclination changes and 3 toolface
  // changes (7). Twice, and one azimuth change (10): 24, plus 1e-6 per
  // degree moved.
  EXPECT_NEAR(PathCost(at, order, costs), 24.0, 1e-2);
}

// Bad input: exit 2 (3 for a file that cannot be read) with the key, and
// nothing written.
TEST(Design, RefusesBadInputNamingItAndWritesNothing) {
  TempDir dir("design-bad");
  const std::string base = ReadFile(kShipped);
  WriteFile(dir / "empty.csv", "inc,tf,azi\n");
  WriteFile(dir / "vertical.csv", "inc,tf,azi\n0,0,0\n0,90,0\n0,180,0\n0,270,0\n0,0,90\n0,90,90\n0,0,180\n0,0,270\n");
  struct Case {
    std::string name, sets;
    int code;
    std::vector<std::string> fragments;
  };
  const std::vector<Case> cases = {
      {"empty candidates", "--set stand.inclination_deg=null --set stand.toolface_deg=null --set stand.azimuth_deg=null "
                           "--set stand.candidates=empty.csv", 3, {"stand.candidates", "empty.csv", "no data rows"}},
      {"inclination beyond 180", "--set 'stand.inclination_deg=[0, 190]'", 2, {"stand.inclination_deg[1]", "[0, 180]"}},
      {"a range backwards", "--set 'stand.inclination_deg={from: 90, to: 10, step: 5}'", 2, {"stand.inclination_deg.to"}},
      {"undeterminable", "--set stand.inclination_deg=null --set stand.toolface_deg=null --set stand.azimuth_deg=null "
                         "--set stand.candidates=vertical.csv", 2, {"can determine model", "undetermined direction", "K_Gx (no effect on any residual)"}},
      {"candidates that barely see a coefficient, and fewer positions allowed than candidates",
       "--set 'stand.inclination_deg=[0, 180]' --set stand.max_positions=10", 2,
       {"no schedule meets it", "all 64 candidate positions", "at sigma", "add candidate positions"}},
      {"unreachable target", "--set target.kind=sigmas --set 'target.sigmas={B_Gx: 1.0e-9}'", 2,
       {"no schedule meets it", "all 1184 candidate positions", "B_Gx at sigma"}},
      {"unreachable within max_positions", "--set target.kind=azimuth_rms --set target.azimuth_rms_deg=0.052 "
                                            "--set stand.max_positions=10", 2, {"10 positions (stand.max_positions)", "AZIM RMS"}},
      {"an unknown target coefficient", "--set target.kind=sigmas --set 'target.sigmas={B_Gq: 1.0e-5}'", 2,
       {"target.sigmas.B_Gq", "not a free coefficient"}},
      {"an unknown key", "--set stand.azimuths=3", 2, {"stand.azimuths"}},
      {"fewer positions than the redundancy needs", "--set stand.max_positions=3", 2, {"target.min_redundancy"}},
      {"a --compare file that is absent", "--compare nothere.csv", 3, {"nothere.csv"}},
  };
  for (const Case& k : cases) {
    WriteFile(dir / "design.yaml", base);
    const auto r = RunIncal("design design.yaml --out out " + k.sets, dir.path().string());
    EXPECT_EQ(r.exit_code, k.code) << k.name << "\n" << r.output;
    for (const std::string& f : k.fragments) EXPECT_NE(r.output.find(f), std::string::npos) << k.name << ": " << f << "\n" << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir / "out")) << k.name;
  }
}

TEST(Design, SimulatesFileScheduleRefusesWhatItCannotUse) {
  TempDir dir("design-sim-bad");
  WriteFile(dir / "s.csv", "inc,tf,azi,temp\n30,0,0,25\n");
  const std::string head = "reference: {gravity: 1.0, field_nT: 50000.0, dip_deg: 60.0}\nmodel: {plugin: linear21}\n";
  WriteFile(dir / "a.yaml", head + "schedule: {kind: file}\n");
  WriteFile(dir / "b.yaml", head + "schedule: {kind: grid, path: s.csv}\n");
  WriteFile(dir / "c.yaml", head + "schedule: {kind: file, path: s.csv}\ntemperature: {values_c: [5, 45]}\n");
  WriteFile(dir / "d.yaml", head + "schedule: {kind: file, path: none.csv}\n");
  EXPECT_NE(RunIncal("simulate a.yaml", dir.path().string()).output.find("schedule.path: missing"), std::string::npos);
  EXPECT_NE(RunIncal("simulate b.yaml", dir.path().string()).output.find("only kind file"), std::string::npos);
  EXPECT_NE(RunIncal("simulate c.yaml", dir.path().string()).output.find("temperature.values_c"), std::string::npos);
  EXPECT_EQ(RunIncal("simulate d.yaml", dir.path().string()).exit_code, 3);
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

}  // namespace
}  // namespace incal
