// A dataset holding only one triad (accelerometer columns only), fitted with
// a single-triad model: reader, objective, statistics, outputs and apply
// must all work without a magnetometer.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "incal/apply.h"
#include "incal/fit.h"
#include "incal/fit_outputs.h"
#include "test_support.h"

namespace incal {
namespace {

const PluginRegistry& Plugins() {
  static const PluginRegistry r(std::vector<std::string>{INCAL_TEST_PLUGIN_DIR, INCAL_BUILD_PLUGIN_DIR});
  return r;
}

TEST(SingleTriad, SimulateFitAndApplyWithAnAccelerometerOnly) {
  SimulationConfig sc = test::StandConfig("test-gravity-only", {}, 41);
  const Simulation sim = Simulate(sc, Plugins());
  ASSERT_FALSE(sim.data.has_magnetic);
  test::TempDir dir("single-triad");
  const std::string csv = SimulationCsv(sim.data);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "station,inc,tf,azi,gx,gy,gz");
  test::WriteFile(dir / "stand.csv", csv);

  FitConfig fc = test::FitConfigFor(sc);
  fc.dataset.path = dir / "stand.csv";
  fc.holdout.kind = HoldoutSpec::kFraction;
  fc.holdout.fraction = 0.2;
  const FitResult r = Fit(fc, Plugins());
  ASSERT_EQ(r.status, FitStatus::kConverged) << r.status_message;
  ASSERT_EQ(r.residual_groups.size(), 1u);
  EXPECT_EQ(r.residual_groups[0].name, "gravity");
  for (size_t i = 0; i < r.coefficients.size(); ++i)
    EXPECT_LT(std::fabs(r.coefficients[i].value - sim.truth[i]), 4 * *r.coefficients[i].sigma) << r.coefficients[i].name;
  // Inclination and toolface only; no azimuth or magnetic QC without a magnetometer.
  EXPECT_GT(r.after_fit.inc.n, 0u);
  EXPECT_GT(r.after_fit.tf.n, 0u);
  EXPECT_EQ(r.after_fit.azi.n, 0u);
  EXPECT_NEAR(r.residual_rms_gravity / sc.noise_g, 1.0, 0.15);

  WriteFitOutputs(r, dir / "out");
  const std::string report = test::ReadFile(dir / "out/report.json");
  EXPECT_EQ(report.find("\"magnetic\""), std::string::npos) << report;
  EXPECT_NE(report.find("\"status\": \"converged\""), std::string::npos);
  const std::string stations = test::ReadFile(dir / "out/stations.csv");
  // Magnetic columns and azimuth are empty fields.
  std::stringstream lines(stations);
  std::string header, row;
  std::getline(lines, header);
  std::getline(lines, row);
  EXPECT_NE(row.find(",,,"), std::string::npos) << row;

  // apply reproduces the fit's corrected vectors from coefficients.yaml.
  const ApplyResult a = Apply(dir / "out/coefficients.yaml", dir / "stand.csv", Plugins());
  ASSERT_EQ(a.stations.g.size(), r.after.g.size());
  for (size_t i = 0; i < a.stations.g.size(); ++i) ASSERT_EQ(a.stations.g[i], r.after.g[i]);
}

}  // namespace
}  // namespace incal
