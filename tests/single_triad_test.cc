// A dataset holding only one triad (accelerometer columns only), fitted with
// a single-triad model: reader, objective, statistics, outputs and apply
// must all work without a magnetometer.
#include <cmath>
#include <sstream>

#include <gtest/gtest.h>

#include "fit/fit.h"
#include "jobs/apply.h"
#include "outputs/fit_outputs.h"
#include "test_support.h"

namespace incal {
namespace {

const PluginRegistry& Plugins() {
  static const PluginRegistry r(test::PluginDirs({INCAL_TEST_PLUGIN_DIR}));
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
  ASSERT_EQ(r.prepared.residual_groups.size(), 1u);
  EXPECT_EQ(r.prepared.residual_groups[0].name, "gravity");
  for (size_t i = 0; i < r.coefficients.size(); ++i)
    EXPECT_LT(std::fabs(r.coefficients[i].value - sim.truth[i]), 4 * *r.coefficients[i].sigma) << r.coefficients[i].name;
  // Inclination and toolface only; no azimuth or magnetic QC without a magnetometer.
  EXPECT_GT(r.evaluation.after_fit.inc.n, 0u);
  EXPECT_GT(r.evaluation.after_fit.tf.n, 0u);
  EXPECT_EQ(r.evaluation.after_fit.azi.n, 0u);
  EXPECT_NEAR(r.evaluation.residual_rms_gravity / sc.noise_g, 1.0, 0.15);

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
  ASSERT_EQ(a.stations.g.size(), r.evaluation.after.g.size());
  for (size_t i = 0; i < a.stations.g.size(); ++i) ASSERT_EQ(a.stations.g[i], r.evaluation.after.g[i]);
}

// The example stand split into an accelerometer file and a magnetometer
// file, each with the stand angles; `keep_angles` false drops them too.
void SplitExample(const test::TempDir& dir, bool keep_angles) {
  std::stringstream lines(test::ReadFile(std::string(INCAL_SOURCE_DIR) + "/data/example/stand.csv"));
  std::string line, g, b, both;
  std::getline(lines, line);
  const std::string angles = keep_angles ? "inc,tf,azi," : "";
  g = "station," + angles + "gx,gy,gz\n", b = "station," + angles + "bx,by,bz\n";
  both = "station," + angles + "gx,gy,gz,bx,by,bz\n";
  while (std::getline(lines, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    const std::string a = keep_angles ? f[1] + "," + f[2] + "," + f[3] + "," : "";
    g += f[0] + "," + a + f[4] + "," + f[5] + "," + f[6] + "\n";
    b += f[0] + "," + a + f[7] + "," + f[8] + "," + f[9] + "\n";
    both += f[0] + "," + a + f[4] + "," + f[5] + "," + f[6] + "," + f[7] + "," + f[8] + "," + f[9] + "\n";
  }
  test::WriteFile(dir / "g.csv", g);
  test::WriteFile(dir / "b.csv", b);
  test::WriteFile(dir / "both.csv", both);
}

std::string ConfigWith(const std::string& data, const std::string& reference, const std::string& objective) {
  return "dataset: {path: " + data + "}\nreference: " + reference + "\nmodel: {plugin: linear21}\n" +
         "objective: {kind: " + objective + "}\nevaluation: {holdout: {every: 5}}\noutput: {dir: out}\n";
}

// A fit needs only the references its triads and objective use: an
// accelerometer alone its gravity, a magnetometer alone its field and dip.
// A missing one that is used is a config error naming it.
TEST(SingleTriad, OnlyTheReferencesTheFittedTriadsUseAreRequired) {
  test::TempDir dir("single-triad-reference");
  SplitExample(dir, true);
  struct Case {
    std::string data, reference;
    int exit_code;
    std::string says;
  };
  const std::vector<Case> cases = {
      {"g.csv", "{gravity: 1.0}", 0, "angle errors"},
      {"b.csv", "{field_nT: 50000.0, dip_deg: 60.0}", 0, "field errors"},
      {"b.csv", "{field_nT: 50000.0}", 2, "reference.dip_deg: missing"},
      {"g.csv", "{field_nT: 50000.0, dip_deg: 60.0}", 2, "reference.gravity: missing"},
      {"both.csv", "{gravity: 1.0, dip_deg: 60.0}", 2, "reference.field_nT: missing"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.data + " " + c.reference);
    test::WriteFile(dir / "fit.yaml", ConfigWith(c.data, c.reference, "reference"));
    std::filesystem::remove_all(dir / "out");
    const test::CommandResult r = test::RunIncal("fit fit.yaml", dir.path().string());
    ASSERT_EQ(r.exit_code, c.exit_code) << r.output;
    EXPECT_NE(r.output.find(c.says), std::string::npos) << r.output;
    if (c.exit_code != 0) {
      EXPECT_FALSE(std::filesystem::exists(dir / "out"));
      continue;
    }
    // What a triad alone cannot have is not printed: no angle table for a
    // magnetometer alone (no inclination without gravity).
    const std::string coefficients = test::ReadFile(dir / "out/coefficients.yaml");
    if (c.data == "b.csv") {
      EXPECT_EQ(r.output.find("angle errors"), std::string::npos) << r.output;
      EXPECT_NE(r.output.find("|B| - B"), std::string::npos) << r.output;
      EXPECT_EQ(coefficients.find("gravity:"), std::string::npos) << coefficients;
    } else {
      EXPECT_EQ(coefficients.find("field_nT"), std::string::npos) << coefficients;
    }
    const test::CommandResult apply = test::RunIncal("apply --coefficients out/coefficients.yaml --data " + c.data +
                                                     " --out out-applied.csv", dir.path().string());
    EXPECT_EQ(apply.exit_code, 0) << apply.output;
  }
}

// Without stand angles (the invariant objective) there are no angle errors
// to print either: the field errors stand in their place.
TEST(SingleTriad, AnInvariantFitWithoutStandAnglesPrintsFieldErrorsNotAnEmptyAngleTable) {
  test::TempDir dir("invariant-no-angles");
  SplitExample(dir, false);
  test::WriteFile(dir / "fit.yaml", ConfigWith("both.csv", "{gravity: 1.0, field_nT: 50000.0, dip_deg: 60.0}", "invariant"));
  const test::CommandResult r = test::RunIncal("fit fit.yaml", dir.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.find("angle errors"), std::string::npos) << r.output;
  for (const char* line : {"|G| - G", "|B| - B", "dip "}) EXPECT_NE(r.output.find(line), std::string::npos) << r.output;
}

}  // namespace
}  // namespace incal
