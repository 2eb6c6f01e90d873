// The invariant (reference-free) objective: exact derivatives, recovery of
// the simulated truth for every built-in model modulo the documented gauge,
// single-triad datasets through the CLI with apply, and what a single
// azimuth plane leaves undetermined.
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <gtest/gtest.h>

#include "base/errors.h"
#include "fit/fit.h"
#include "fit/fit_stages.h"
#include "outputs/fit_outputs.h"
#include "test_support.h"

namespace incal {
namespace {

const PluginRegistry& Plugins() {
  static const PluginRegistry r(test::PluginDirs({INCAL_TEST_PLUGIN_DIR}));
  return r;
}

FitConfig InvariantConfig(const SimulationConfig& sc) {
  FitConfig fc = test::FitConfigFor(sc);
  fc.objective.kind = ObjectiveKind::kInvariant;
  return fc;
}

// L lower-triangular with L^T L = S (the Cholesky factor of S reversed).
Eigen::Matrix3d LowerFactor(const Eigen::Matrix3d& S) {
  Eigen::Matrix3d P = Eigen::Matrix3d::Zero();
  P(0, 2) = P(1, 1) = P(2, 0) = 1;
  const Eigen::Matrix3d C = Eigen::LLT<Eigen::Matrix3d>(P * S * P).matrixL();
  return P * C.transpose() * P;
}

// A full-matrix truth expressed in the invariant fit's gauge: the rotation Q
// that makes M_G lower-triangular, applied to everything both triads output.
std::vector<double> InLowerTriangularGauge(std::vector<double> p) {
  Eigen::Matrix3d MG, MB;
  for (int i = 0; i < 9; ++i) MG(i / 3, i % 3) = p[i], MB(i / 3, i % 3) = p[12 + i];
  const Eigen::Matrix3d L = LowerFactor(MG.transpose() * MG);
  const Eigen::Matrix3d Q = L * MG.inverse();
  const Eigen::Matrix3d MB2 = Q * MB;
  const Eigen::Vector3d bG = Q * Eigen::Vector3d(p[9], p[10], p[11]), bB = Q * Eigen::Vector3d(p[21], p[22], p[23]);
  for (int i = 0; i < 9; ++i) p[i] = L(i / 3, i % 3), p[12 + i] = MB2(i / 3, i % 3);
  for (int k = 0; k < 3; ++k) p[9 + k] = bG[k], p[21 + k] = bB[k];
  return p;
}

TEST(InvariantObjective, JacobianMatchesCentralDifferencesForEveryModel) {
  for (const std::string model : {"linear21", "full-matrix", "polynomial"}) {
    SimulationConfig sc = test::StandConfig(model, {}, 11);
    const Simulation sim = Simulate(sc, Plugins());
    FitConfig fc = InvariantConfig(sc);
    fc.objective.sigma_dip_deg = 1.0;  // dip residuals of order 1, like the magnitudes'
    FitResult r;
    FitSetup setup = PrepareFit(fc, Plugins(), std::make_shared<Dataset>(sim.data), &r);
    ASSERT_EQ(setup.objective->groups().size(), 3u) << model;  // gravity, magnetic, dip
    EXPECT_EQ(setup.objective->groups()[2].name, "dip");
    auto problem = setup.Problem(*setup.objective, setup.map);
    // Away from the optimum, so every residual and derivative is exercised:
    // zero-valued angles, biases and off-diagonal terms get offsets of their
    // own size (a tiny value would make the helper's relative step vanish in
    // rounding), scales a relative change.
    std::vector<double> p = setup.start;
    const size_t P = setup.model->num_parameters();
    for (size_t i = 0; i < P; ++i) {
      const int group = setup.table.groups[i], kind = setup.table.kinds[i];
      const double total = group == INCAL_GROUP_GRAVITY ? fc.reference.gravity : fc.reference.field_nT;
      double typical_scale = 0;
      for (size_t j = 0; j < P; ++j)
        if (setup.table.groups[j] == group && (setup.table.kinds[j] == INCAL_KIND_SCALE || setup.table.kinds[j] == INCAL_KIND_MATRIX))
          typical_scale = std::max(typical_scale, std::fabs(p[j]));
      const double wiggle = 1.5 + std::sin(2.0 * i);
      if (kind == INCAL_KIND_ANGLE) p[i] += 1e-2 * wiggle;
      else if (kind == INCAL_KIND_BIAS) p[i] += 1e-2 * total * wiggle;
      else if (kind == INCAL_KIND_NONLINEAR) p[i] += 1e-3 * total * wiggle;
      else if (std::fabs(p[i]) < 1e-3 * typical_scale) p[i] += 1e-3 * typical_scale * wiggle;
      else p[i] *= 1.0 + 1e-3 * std::sin(3.0 * i + 1);
    }
    const std::vector<double> x = setup.map.ToFree(p);
    SCOPED_TRACE(model);
    test::ExpectJacobianMatchesCentralDifferences(*problem, x, 1e-6);
  }
}

// Fits recover the truth within 4 sigma (the gauge-held coefficients have
// no sigma and are compared exactly after the gauge transform).
TEST(InvariantObjective, RecoversTheTruthOfEveryBuiltInModelModuloTheGauge) {
  struct Case {
    std::string model;
    OptionList options;
    bool full;  // a full matrix: rotation gauge
  };
  for (const Case& c : {Case{"linear21", {}, false}, Case{"full-matrix", {}, true},
                        Case{"polynomial", {{"order", "3"}}, false},
                        Case{"polynomial", {{"order", "2"}, {"matrix", "full"}}, true}}) {
    SCOPED_TRACE(c.model + (c.full ? " (full)" : ""));
    SimulationConfig sc = test::StandConfig(c.model, c.options, 23);
    const Simulation sim = Simulate(sc, Plugins());
    const FitResult r = Fit(InvariantConfig(sc), Plugins(), std::make_shared<Dataset>(sim.data));
    ASSERT_EQ(r.status, FitStatus::kConverged) << r.status_message;
    EXPECT_EQ(r.solve.start, "gravity ellipsoid, magnetic ellipsoid");
    const std::vector<double> truth = c.full ? InLowerTriangularGauge(sim.truth) : sim.truth;
    if (c.full) {
      // The accelerometer's matrix is held lower-triangular, one element per rotation axis.
      EXPECT_EQ(r.prepared.gauge_fixed, (std::vector<std::string>{"M_G23", "M_G13", "M_G12"}));
      ASSERT_EQ(r.prepared.gauge.size(), 3u);
      EXPECT_NE(r.prepared.gauge[0].find("rotation about x of both triads"), std::string::npos) << r.prepared.gauge[0];
    } else {
      EXPECT_TRUE(r.prepared.gauge.empty()) << r.prepared.gauge[0];
    }
    for (size_t i = 0; i < r.coefficients.size(); ++i) {
      const CoefficientReport& k = r.coefficients[i];
      if (k.gauge) {
        EXPECT_NEAR(k.value, truth[i], 1e-12) << k.name;
        continue;
      }
      ASSERT_TRUE(k.sigma.has_value()) << k.name;
      EXPECT_LT(std::fabs(k.value - truth[i]), 4 * *k.sigma) << k.name << " fit " << k.value << " truth " << truth[i];
    }
  }
}

// With the truth's own magnitudes the invariant residuals follow the noise.
TEST(InvariantObjective, MagnitudeResidualsMatchTheSimulatedNoise) {
  SimulationConfig sc = test::StandConfig("linear21", {}, 5, 2e-4, 40.0);
  sc.schedule.repeat = 4;
  const Simulation sim = Simulate(sc, Plugins());
  const FitResult r = Fit(InvariantConfig(sc), Plugins(), std::make_shared<Dataset>(sim.data));
  ASSERT_EQ(r.status, FitStatus::kConverged) << r.status_message;
  // The magnitude of a vector with isotropic noise sigma per component has
  // noise sigma along it; 896 stations give the RMS to about 2.4%.
  EXPECT_NEAR(r.evaluation.residual_rms_gravity / sc.noise_g, 1.0, 0.1);
  EXPECT_NEAR(r.evaluation.residual_rms_magnetic / sc.noise_b, 1.0, 0.1);
}

// An azimuth-0 stand keeps gravity, the field and the tool axis in one
// vertical plane: a rotation of the magnetometer about the tool axis
// changes the dip only to second order, so Qr4 is not determined.
TEST(InvariantObjective, SingleAzimuthScheduleNamesTheMisalignmentItCannotDetermine) {
  SimulationConfig sc = test::StandConfig("linear21", {}, 31);
  sc.schedule.azi_deg = {0};
  const Simulation sim = Simulate(sc, Plugins());
  const FitResult r = Fit(InvariantConfig(sc), Plugins(), std::make_shared<Dataset>(sim.data));
  EXPECT_EQ(r.status, FitStatus::kFailed);
  EXPECT_NE(r.status_message.find("Qr4"), std::string::npos) << r.status_message;
  for (const auto& k : r.coefficients)
    if (k.name != "Qr4") {
      EXPECT_FALSE(k.weak) << k.name;
    }
  // The same stand with the reference objective determines it.
  FitConfig ref = test::FitConfigFor(sc);
  EXPECT_EQ(Fit(ref, Plugins(), std::make_shared<Dataset>(sim.data)).status, FitStatus::kConverged);
}

TEST(InvariantObjective, ReferenceObjectiveWithoutStandAnglesSaysWhy) {
  SimulationConfig sc = test::StandConfig("linear21", {}, 3);
  Simulation sim = Simulate(sc, Plugins());
  sim.data.has_angles = false;
  sim.data.angles.clear();
  FitConfig fc = test::FitConfigFor(sc);
  try {
    Fit(fc, Plugins(), std::make_shared<Dataset>(sim.data));
    FAIL() << "expected a DataError";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("objective.kind: invariant"), std::string::npos) << e.what();
  }
  // Without angles every row is a station, and the invariant fit needs none.
  const FitResult r = Fit(InvariantConfig(sc), Plugins(), std::make_shared<Dataset>(sim.data));
  EXPECT_EQ(r.status, FitStatus::kConverged) << r.status_message;
  EXPECT_EQ(r.evaluation.after_fit.inc.n, 0u);
}

// Only the triad in the file is fitted, reported and applied.
TEST(InvariantObjective, AccelerometerOnlyAndMagnetometerOnlyFilesThroughTheCli) {
  test::TempDir dir("invariant-cli");
  const std::string stand = test::ReadFile(std::string(INCAL_SOURCE_DIR) + "/data/example/stand.csv");
  std::string g = "station,gx,gy,gz\n", b = "station,bx,by,bz\n";
  std::stringstream lines(stand);
  std::string line;
  std::getline(lines, line);
  ASSERT_EQ(line.substr(0, 30), "station,inc,tf,azi,gx,gy,gz,bx");
  while (std::getline(lines, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    g += f[0] + "," + f[4] + "," + f[5] + "," + f[6] + "\n";
    b += f[0] + "," + f[7] + "," + f[8] + "," + f[9] + "\n";
  }
  test::WriteFile(dir / "g.csv", g);
  test::WriteFile(dir / "b.csv", b);
  const std::string config = std::string(INCAL_SOURCE_DIR) + "/configs/fit.yaml";
  for (const std::string triad : {"g", "b"}) {
    for (const std::string model : {"linear21", "full-matrix", "polynomial"}) {
      SCOPED_TRACE(triad + " " + model);
      const std::string out = dir / ("out-" + triad + "-" + model);
      const test::CommandResult fit = test::RunIncal("fit '" + config + "' --data '" + dir / (triad + ".csv") +
                                                     "' --set objective.kind=invariant --set model.plugin=" + model +
                                                     " --out '" + out + "'");
      ASSERT_EQ(fit.exit_code, 0) << fit.output;
      const std::string coefficients = test::ReadFile(out + "/coefficients.yaml");
      const bool grav = triad == "g";
      EXPECT_NE(coefficients.find(grav ? "triads: [gravity]" : "triads: [magnetic]"), std::string::npos);
      // Only that triad's coefficients, and never the alignment between the triads.
      EXPECT_EQ(coefficients.find(grav ? "_B" : "_G"), std::string::npos) << coefficients;
      EXPECT_EQ(coefficients.find("Qr"), std::string::npos);
      const std::string report = test::ReadFile(out + "/report.json");
      const size_t at = report.find("\"triads\": [");
      ASSERT_NE(at, std::string::npos);
      const std::string listed = report.substr(at, report.find(']', at) - at);
      EXPECT_NE(listed.find(grav ? "gravity" : "magnetic"), std::string::npos) << listed;
      EXPECT_EQ(listed.find(grav ? "magnetic" : "gravity"), std::string::npos) << listed;
      const test::CommandResult apply = test::RunIncal("apply --coefficients '" + out + "/coefficients.yaml' --data '" +
                                                       dir / (triad + ".csv") + "' --out '" + out + "/applied.csv'");
      ASSERT_EQ(apply.exit_code, 0) << apply.output;
      // apply reproduces the fit's corrected vectors, field for field.
      std::stringstream fitted(test::ReadFile(out + "/stations.csv")), applied(test::ReadFile(out + "/applied.csv"));
      std::string fl, al;
      std::getline(fitted, fl), std::getline(applied, al);
      EXPECT_EQ(al, "station,Gx,Gy,Gz,Bx,By,Bz,inc,tf,azi,g_total,b_total,dip");
      size_t rows = 0;
      while (std::getline(fitted, fl) && std::getline(applied, al)) {
        auto fields = [](const std::string& l) {
          std::vector<std::string> f;
          std::stringstream ss(l);
          for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
          return f;
        };
        const std::vector<std::string> ff = fields(fl), af = fields(al);
        ASSERT_GE(ff.size(), 9u);
        for (int k = 0; k < 6; ++k) ASSERT_EQ(ff[2 + k], af[1 + k]) << fl << "\n" << al;
        for (int k = 0; k < 3; ++k) ASSERT_EQ(ff[2 + k].empty(), !grav);
        ++rows;
      }
      EXPECT_EQ(rows, 224u);
    }
  }
}


// The same optimum from every solver, and the objective's interplay with
// temperature terms, fixed coefficients and bounds.
TEST(InvariantObjective, EverySolverTemperatureTermsFixedAndBounds) {
  SimulationConfig sc = test::StandConfig("linear21", {}, 17);
  const Simulation sim = Simulate(sc, Plugins());
  std::vector<FitResult> fits;
  for (const std::string solver : {"gauss-newton", "ceres-lm", "ipopt"}) {
    FitConfig fc = InvariantConfig(sc);
    fc.solver.plugin = solver;
    fits.push_back(Fit(fc, Plugins(), std::make_shared<Dataset>(sim.data)));
    ASSERT_EQ(fits.back().status, FitStatus::kConverged) << solver << ": " << fits.back().status_message;
  }
  // Within the 1e-3 sigma of the solver conformance tests (each solver
  // stops on its own tolerance; measured: ceres-lm within 1e-5 sigma).
  for (size_t f = 1; f < fits.size(); ++f)
    for (size_t i = 0; i < fits[0].coefficients.size(); ++i)
      EXPECT_NEAR(fits[f].coefficients[i].value, fits[0].coefficients[i].value, 1e-3 * *fits[0].coefficients[i].sigma)
          << fits[f].prepared.solver << " " << fits[0].coefficients[i].name;

  // fixed and bounds: Qr6 held at nominal, Qr4 bounded tighter than its truth.
  FitConfig fb = InvariantConfig(sc);
  fb.solver.plugin = "ceres-lm";
  fb.fixed = {"Qr6"};
  size_t qr4 = 0;
  while (sim.names[qr4] != "Qr4") ++qr4;
  const double bound = 0.5 * std::fabs(sim.truth[qr4]);
  fb.bounds.push_back({"Qr4", -bound, bound});
  const FitResult b = Fit(fb, Plugins(), std::make_shared<Dataset>(sim.data));
  for (const auto& c : b.coefficients) {
    if (c.name == "Qr6") {
      EXPECT_TRUE(c.fixed && c.value == 0.0);
    }
    if (c.name == "Qr4") {
      EXPECT_LE(std::fabs(c.value), bound * (1 + 1e-9));
    }
  }

  // Hot/cold tumbles with a drifting truth: the temperature terms are recovered too.
  SimulationConfig st = test::StandConfig("linear21", {}, 19);
  st.temperature.values_c = {5, 45, 85};
  st.temperature.order = 1;
  const Simulation ts = Simulate(st, Plugins());
  FitConfig ft = InvariantConfig(st);
  ft.temperature.order = 1;
  const FitResult t = Fit(ft, Plugins(), std::make_shared<Dataset>(ts.data));
  ASSERT_EQ(t.status, FitStatus::kConverged) << t.status_message;
  ASSERT_EQ(t.coefficients.size(), 42u);
  for (size_t i = 0; i < t.coefficients.size(); ++i)
    EXPECT_LT(std::fabs(t.coefficients[i].value - ts.truth[i]), 4 * *t.coefficients[i].sigma) << t.coefficients[i].name;
}

// Rows of a continuous recording, some taken while the tool accelerates: a
// robust loss leaves them out of the fit, a plain fit is pulled by them.
TEST(InvariantObjective, RobustLossHandlesDynamicAcceleration) {
  SimulationConfig sc = test::StandConfig("linear21", {}, 29);
  sc.schedule.kind = ScheduleKind::kRandom;
  sc.schedule.count = 600;
  Simulation sim = Simulate(sc, Plugins());
  sim.data.has_angles = false;
  sim.data.angles.clear();
  sim.data.has_magnetic = false;
  sim.data.raw_b.clear();
  // Every tenth row: 5% more specific force along the reading (a hand-held
  // tool accelerating at 0.05 g).
  for (size_t s = 0; s < sim.data.size(); s += 10)
    for (int k = 0; k < 3; ++k) sim.data.raw_g[3 * s + k] *= 1.05;
  // Largest |error| over the accelerometer's coefficients in units of the
  // robust fit's sigmas (a plain fit's own sigmas are inflated by the rows it
  // cannot fit).
  auto errors = [&](const FitResult& r, const FitResult& yardstick) {
    double worst = 0;
    for (size_t i = 0; i < r.coefficients.size(); ++i)
      if (!r.coefficients[i].unused)
        worst = std::max(worst, std::fabs(r.coefficients[i].value - sim.truth[i]) / *yardstick.coefficients[i].sigma);
    return worst;
  };
  FitConfig plain = InvariantConfig(sc);
  const FitResult p = Fit(plain, Plugins(), std::make_shared<Dataset>(sim.data));
  FitConfig robust = plain;
  robust.objective.loss.kind = LossKind::kCauchy;
  robust.objective.loss.scale = 3.0;
  const FitResult r = Fit(robust, Plugins(), std::make_shared<Dataset>(sim.data));
  ASSERT_EQ(r.status, FitStatus::kConverged) << r.status_message;
  EXPECT_LT(errors(r, r), 4.0);  // within the noise
  EXPECT_GT(errors(p, r), 4.0);  // beyond it
}

}  // namespace
}  // namespace incal
