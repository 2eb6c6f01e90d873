// One conformance suite for every solver plugin: on the same
// simulated problems every solver reaches the optimum of an independent
// reference (a dense Gauss-Newton written here: QR of the full Jacobian, no
// plugin, no normal equations) within 1e-3 sigma, with the same covariance, honour bounds, stop on
// max_iterations with not_converged, report failure on a rank-deficient
// problem, and agree on the robust optimum. A solver that was not built
// (its engine missing) is skipped with a message, never passed silently.
#include <cmath>
#include <functional>
#include <map>
#include <set>

#include <Eigen/QR>
#include <gtest/gtest.h>

#include "base/errors.h"
#include "base/warnings.h"
#include "fit/fit.h"
#include "fit/fit_stages.h"
#include "plugin_host/plugin_options.h"
#include "plugin_host/solver.h"
#include "test_support.h"

namespace incal {
namespace {

const std::vector<std::string> kExpectedSolvers = {"gauss-newton", "ceres-lm", "ipopt"};

class SolverConformance : public testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    bool found = false;
    for (const LoadedPlugin* p : test::BuildPlugins().List(INCAL_PLUGIN_SOLVER)) found |= GetParam() == p->plugin->name;
    if (!found) GTEST_SKIP() << "solver plugin '" << GetParam() << "' was not built (its engine is missing)";
  }
  FitResult FitWith(const SimulationConfig& sc, const Simulation& sim, const std::string& solver,
                    const std::function<void(FitConfig*)>& edit = nullptr) const {
    FitConfig fc = test::FitConfigFor(sc, solver);
    if (edit) edit(&fc);
    return Fit(fc, test::BuildPlugins(), std::make_shared<Dataset>(sim.data));
  }
};

// The optimum by dense Gauss-Newton steps solved by column-pivoted QR of the
// Jacobian itself, from the same start a fit uses, to a step below 1e-12 of
// the coefficients' scale.
std::vector<double> ReferenceOptimum(const FitConfig& fc, const Simulation& sim) {
  FitResult scratch;
  const FitSetup setup = PrepareFit(fc, test::BuildPlugins(), std::make_shared<Dataset>(sim.data), &scratch);
  const auto problem = setup.Problem(*setup.objective, setup.map);
  std::vector<double> x = setup.map.ToFree(scratch.prepared.initial);
  const size_t m = problem->num_residuals(), P = problem->num_parameters();
  std::vector<double> r(m), jac(m * P);
  for (int it = 0; it < 50; ++it) {
    problem->Jacobian(x.data(), r.data(), jac.data());
    const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(jac.data(), m, P);
    const Eigen::VectorXd dx = J.colPivHouseholderQr().solve(-Eigen::Map<const Eigen::VectorXd>(r.data(), m));
    double rel = 0;
    for (size_t i = 0; i < P; ++i) {
      rel = std::max(rel, std::fabs(dx[i]) / (std::fabs(x[i]) + 1e-3));
      x[i] += dx[i];
    }
    if (rel < 1e-12) break;
  }
  return setup.map.ToFull(x.data());
}

std::vector<std::string> ModelNames() {
  std::vector<std::string> out;
  for (const LoadedPlugin* p : test::BuildPlugins().List(INCAL_PLUGIN_MODEL)) out.emplace_back(p->plugin->name);
  return out;
}

TEST_P(SolverConformance, ReachesTheSameOptimumAndCovarianceOnEveryModel) {
  for (const std::string& model : ModelNames()) {
    for (unsigned long seed : {1ul, 2ul}) {
      const SimulationConfig sc = test::StandConfig(model, {}, seed);
      const Simulation sim = Simulate(sc, test::BuildPlugins());
      const std::vector<double> reference = ReferenceOptimum(test::FitConfigFor(sc, GetParam()), sim);
      const FitResult ref = FitWith(sc, sim, "gauss-newton");
      const FitResult r = FitWith(sc, sim, GetParam());
      ASSERT_EQ(r.status, FitStatus::kConverged) << model << ": " << r.status_message;
      for (size_t i = 0; i < r.coefficients.size(); ++i) {
        const double sigma = *r.coefficients[i].sigma;
        EXPECT_LT(std::fabs(r.coefficients[i].value - reference[i]), 1e-3 * sigma)
            << model << " seed " << seed << " " << r.coefficients[i].name;
        // Covariance: the same at the same optimum, whichever solver found it.
        EXPECT_NEAR(sigma / *ref.coefficients[i].sigma, 1.0, 1e-6) << model << " " << r.coefficients[i].name;
      }
    }
  }
}

TEST_P(SolverConformance, HonoursBoundsOrRefusesThem) {
  const SimulationConfig sc = test::StandConfig("linear21", {}, 3);
  const Simulation sim = Simulate(sc, test::BuildPlugins());
  const FitResult free_fit = FitWith(sc, sim, "gauss-newton");
  const double qr4 = free_fit.coefficients[18].value, s = *free_fit.coefficients[18].sigma;
  // A box that excludes the free optimum by 20 sigma on the high side.
  auto bounded = [&](FitConfig* c) { c->bounds = {{"Qr4", qr4 - 40 * s, qr4 - 20 * s}, {"gravity", -10, 10}}; };
  Solver probe(test::BuildPlugins().Find(INCAL_PLUGIN_SOLVER, GetParam()), {}, "t");
  if (!probe.supports_bounds()) {
    EXPECT_THROW(FitWith(sc, sim, GetParam(), bounded), ConfigError);
    return;
  }
  const FitResult r = FitWith(sc, sim, GetParam(), bounded);
  ASSERT_EQ(r.status, FitStatus::kConverged) << r.status_message;
  // On the bound: never outside it, and at the bounded optimum to the same
  // 1e-3 sigma the solvers must agree to (an interior-point method stops
  // just inside an active bound).
  EXPECT_LE(r.coefficients[18].value, qr4 - 20 * s);
  EXPECT_NEAR(r.coefficients[18].value, qr4 - 20 * s, 1e-3 * s);
  for (const auto& c : r.coefficients) {
    if (c.group == CoefficientGroup::kGravity) {
      EXPECT_TRUE(c.value >= -10 && c.value <= 10) << c.name;
    }
  }
}

TEST_P(SolverConformance, StopsAtMaxIterationsAsNotConverged) {
  const SimulationConfig sc = test::StandConfig("linear21", {}, 4);
  const Simulation sim = Simulate(sc, test::BuildPlugins());
  const FitResult r = FitWith(sc, sim, GetParam(), [](FitConfig* c) { c->solver.options = {{"max_iterations", "1"}}; });
  EXPECT_EQ(r.status, FitStatus::kNotConverged) << r.status_message;
  EXPECT_EQ(r.ExitCode(), kExitNotConverged);
}

TEST_P(SolverConformance, ReportsFailureOnARankDeficientProblem) {
  SimulationConfig sc = test::StandConfig("linear21", {}, 5);
  sc.schedule.inc_deg = {60};
  sc.schedule.tf_deg = {30};
  sc.schedule.azi_deg = {45};
  sc.schedule.repeat = 40;
  const Simulation sim = Simulate(sc, test::BuildPlugins());
  const FitResult r = FitWith(sc, sim, GetParam());
  EXPECT_EQ(r.status, FitStatus::kFailed) << r.status_message;
  EXPECT_EQ(r.ExitCode(), kExitNotConverged);
  EXPECT_FALSE(r.assessment.identifiability.weak.empty());
  for (const auto& c : r.coefficients) EXPECT_FALSE(c.sigma.has_value());
}

TEST_P(SolverConformance, RobustLossRecoversTruthDespiteMisSetStations) {
  SimulationConfig sc = test::StandConfig("linear21", {}, 8);
  sc.outliers = 6;
  sc.outlier_tf_deg = 10.0;
  const Simulation sim = Simulate(sc, test::BuildPlugins());
  const FitResult plain = FitWith(sc, sim, GetParam());
  for (const char* kind : {"huber", "cauchy"}) {
    auto robust_cfg = [&](FitConfig* c) { ASSERT_TRUE(FromString(kind, &c->objective.loss.kind)); };
    const FitResult ref = FitWith(sc, sim, "gauss-newton", robust_cfg);
    const FitResult r = FitWith(sc, sim, GetParam(), robust_cfg);
    ASSERT_EQ(r.status, FitStatus::kConverged) << kind << ": " << r.status_message;
    double plain_worst = 0;
    for (size_t i = 0; i < r.coefficients.size(); ++i) {
      const double sigma = *r.coefficients[i].sigma;
      EXPECT_LT(std::fabs(r.coefficients[i].value - sim.truth[i]), 4 * sigma) << kind << " " << r.coefficients[i].name;
      EXPECT_LT(std::fabs(r.coefficients[i].value - ref.coefficients[i].value), 1e-3 * sigma)
          << kind << " " << r.coefficients[i].name;
      plain_worst = std::max(plain_worst, std::fabs(plain.coefficients[i].value - sim.truth[i]) / sigma);
    }
    // The plain fit is visibly pulled away (in the robust fit's sigmas).
    EXPECT_GT(plain_worst, 8.0) << kind;
    // The mis-set stations are the ones flagged.
    std::set<std::string> flagged;
    for (size_t i = 0; i < r.evaluation.largest_residuals.size() && flagged.size() < sim.outlier_stations.size(); ++i)
      flagged.insert(r.evaluation.largest_residuals[i].station);
    EXPECT_EQ(flagged, std::set<std::string>(sim.outlier_stations.begin(), sim.outlier_stations.end())) << kind;
  }
}

// One name per notion: the settings every solver has are spelt alike, and a
// renamed option still works, the same to the bit, with a warning naming its
// new name; giving both names is an error.
TEST_P(SolverConformance, SharedSettingsHaveOneNameAndOldNamesStillWork) {
  const LoadedPlugin& plugin = test::BuildPlugins().Find(INCAL_PLUGIN_SOLVER, GetParam());
  std::set<std::string> declared;
  for (const char* const* k = plugin.plugin->option_names; k && *k; ++k) declared.insert(*k);
  for (const char* shared : {"max_iterations", "verbose"}) EXPECT_EQ(declared.count(shared), 1u) << shared;
  for (const char* old : {"max_iter", "parameter_tolerance"}) EXPECT_EQ(declared.count(old), 0u) << old;

  const std::map<std::string, std::string> value = {{"max_iterations", "50"}, {"step_tolerance", "1e-9"}};
  const SimulationConfig sc = test::StandConfig("linear21", {}, 5);
  const Simulation sim = Simulate(sc, test::BuildPlugins());
  std::vector<std::string> warnings;
  const WarningHandler previous = SetWarningHandler([&](const std::string& m) { warnings.push_back(m); });
  for (const char* const* r = RenamedOptions(*plugin.plugin); r && r[0]; r += 2) {
    const std::string old_key = r[0], new_key = r[1];
    ASSERT_EQ(value.count(new_key), 1u) << "add a test value for " << new_key;
    const std::string v = value.at(new_key);
    const FitResult renamed = FitWith(sc, sim, GetParam(), [&](FitConfig* c) { c->solver.options = {{new_key, v}}; });
    const FitResult old = FitWith(sc, sim, GetParam(), [&](FitConfig* c) { c->solver.options = {{old_key, v}}; });
    EXPECT_EQ(old.assessment.final_params, renamed.assessment.final_params) << old_key;
    ASSERT_FALSE(warnings.empty()) << old_key;
    EXPECT_NE(warnings.back().find("solver.options." + old_key + " is deprecated"), std::string::npos) << warnings.back();
    EXPECT_NE(warnings.back().find(new_key), std::string::npos) << warnings.back();
    EXPECT_THROW(FitWith(sc, sim, GetParam(), [&](FitConfig* c) { c->solver.options = {{old_key, v}, {new_key, v}}; }),
                 ConfigError);
  }
  SetWarningHandler(previous);
}

INSTANTIATE_TEST_SUITE_P(AllSolvers, SolverConformance, testing::ValuesIn(kExpectedSolvers),
                         [](const testing::TestParamInfo<std::string>& info) {
                           std::string n = info.param;
                           for (auto& c : n)
                             if (c == '-') c = '_';
                           return n;
                         });

}  // namespace
}  // namespace incal
