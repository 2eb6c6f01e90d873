// Fits through the library API: solver behaviour (poor start, iteration
// limit, rank deficiency), fixed coefficients, holdout, statistics.
#include <cmath>
#include <thread>

#include <gtest/gtest.h>

#include "base/errors.h"
#include "fit/fit.h"
#include "plugin_host/model.h"
#include "plugin_host/solver.h"
#include "problem/least_squares_problem.h"
#include "problem/objective.h"
#include "problem/reference_objective.h"
#include "test_support.h"

namespace incal {
namespace {

struct Stand {
  SimulationConfig sim_config;
  Simulation sim;
  std::shared_ptr<Dataset> data;
  FitConfig fit;
};

Stand MakeStand(unsigned long seed = 1) {
  Stand s;
  s.sim_config = test::StandConfig("linear21", {}, seed);
  s.sim = Simulate(s.sim_config, test::BuildPlugins());
  s.data = std::make_shared<Dataset>(s.sim.data);
  s.fit = test::FitConfigFor(s.sim_config);
  return s;
}

TEST(GaussNewton, ConvergesFromPoorStartToTheSameOptimum) {
  Stand s = MakeStand();
  const FitResult ref = Fit(s.fit, test::BuildPlugins(), s.data);
  ASSERT_EQ(ref.status, FitStatus::kConverged);
  // Same problem through the solver interface, from a start far off: scales
  // 30% off, biases of 5% of the field, angles of 3 degrees.
  Model model(test::BuildPlugins().Find(INCAL_PLUGIN_MODEL, "linear21"), {}, "t");
  auto objective = MakeReferenceObjective(*s.data, s.fit.reference, {}, true, true);
  std::vector<size_t> all(s.data->size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = i;
  std::vector<double> start = ref.initial;
  for (int i = 0; i < 3; ++i) start[i] *= 1.3, start[6 + i] *= 0.7, start[3 + i] = 0.05, start[9 + i] = 2500;
  for (int i = 12; i < 21; ++i) start[i] = 0.05 * ((i % 2) ? 1 : -1);
  LeastSquaresProblem problem(*s.data, model, *objective, all, ParameterMap::AllFree(start));
  SolveContext ctx;
  const incal_problem cp = problem.CProblem(&ctx);
  Solver gn(test::BuildPlugins().Find(INCAL_PLUGIN_SOLVER, "gauss-newton"), {}, "t");
  std::vector<double> x = start;
  const incal_solve_summary sum = gn.Solve(cp, x.data());
  ASSERT_EQ(sum.status, INCAL_SOLVE_CONVERGED) << sum.message;
  EXPECT_LT(sum.final_cost, sum.initial_cost);
  for (size_t i = 0; i < x.size(); ++i)
    EXPECT_NEAR(x[i], ref.final_params[i], 1e-6 * *ref.coefficients[i].sigma) << ref.coefficients[i].name;
}

TEST(GaussNewton, StopsAtMaxIterationsAsNotConverged) {
  Stand s = MakeStand();
  s.fit.solver.options = {{"max_iterations", "1"}};
  const FitResult r = Fit(s.fit, test::BuildPlugins(), s.data);
  EXPECT_EQ(r.status, FitStatus::kNotConverged) << r.status_message;
  EXPECT_EQ(r.iterations, 1);
  EXPECT_EQ(r.ExitCode(), kExitNotConverged);
}

TEST(GaussNewton, RejectsUnknownAndBadOptions) {
  Stand s = MakeStand();
  s.fit.solver.options = {{"max_iteratons", "5"}};
  try {
    Fit(s.fit, test::BuildPlugins(), s.data);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'max_iterations'"), std::string::npos) << e.what();
  }
  s.fit.solver.options = {{"max_iterations", "many"}};
  EXPECT_THROW(Fit(s.fit, test::BuildPlugins(), s.data), ConfigError);
}

TEST(Fit, RankDeficientStandIsReportedWithTheCoefficientsNamed) {
  // Every station at one stand position: most coefficients are not determined.
  Stand s;
  s.sim_config = test::StandConfig("linear21", {}, 2);
  s.sim_config.schedule.inc_deg = {60};
  s.sim_config.schedule.tf_deg = {30};
  s.sim_config.schedule.azi_deg = {45};
  s.sim_config.schedule.repeat = 40;
  s.sim = Simulate(s.sim_config, test::BuildPlugins());
  const FitResult r = Fit(test::FitConfigFor(s.sim_config), test::BuildPlugins(), std::make_shared<Dataset>(s.sim.data));
  EXPECT_EQ(r.status, FitStatus::kFailed);
  EXPECT_EQ(r.ExitCode(), kExitNotConverged);
  EXPECT_LT(r.identifiability.rank, 21u);
  EXPECT_FALSE(r.identifiability.weak.empty());
  EXPECT_NE(r.status_message.find("rank-deficient"), std::string::npos) << r.status_message;
  for (const auto& c : r.coefficients) EXPECT_FALSE(c.sigma.has_value()) << c.name;
}

TEST(Fit, FixedCoefficientsAndGroupsStayAtNominal) {
  Stand s = MakeStand();
  s.fit.fixed = {"Qr6", "alignment"};
  const FitResult r = Fit(s.fit, test::BuildPlugins(), s.data);
  ASSERT_EQ(r.status, FitStatus::kConverged);
  EXPECT_EQ(r.free_names.size(), 18u);
  for (const auto& c : r.coefficients)
    if (c.group == CoefficientGroup::kAlignment) {
      EXPECT_TRUE(c.fixed);
      EXPECT_EQ(c.value, 0.0);
      EXPECT_FALSE(c.sigma.has_value());
    }
  s.fit.fixed = {"Qr7"};
  try {
    Fit(s.fit, test::BuildPlugins(), s.data);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("model.fixed[0]"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("did you mean"), std::string::npos) << e.what();
  }
}

TEST(Fit, HoldoutStationsAreNotFitted) {
  Stand s = MakeStand();
  s.fit.holdout.kind = HoldoutSpec::kEvery;
  s.fit.holdout.every = 4;
  const FitResult r = Fit(s.fit, test::BuildPlugins(), s.data);
  ASSERT_EQ(r.status, FitStatus::kConverged);
  EXPECT_EQ(r.holdout_stations, s.data->size() / 4);
  EXPECT_EQ(r.fit_stations + r.holdout_stations, s.data->size());
  EXPECT_EQ(r.after_holdout.inc.n, r.holdout_stations);
  // Held-out errors after calibration are of the same order as fitted ones
  // and far below the uncalibrated ones.
  EXPECT_LT(r.after_holdout.azi.rms, 0.5 * r.before_holdout.azi.rms);
  EXPECT_LT(r.after_holdout.inc.rms, 3.0 * r.after_fit.inc.rms);
}

TEST(Fit, CalibratedAnglesMatchNoiseLevel) {
  // With noise sigma_g per axis, inclination error ~ sigma_g / G rad.
  Stand s = MakeStand(4);
  const FitResult r = Fit(s.fit, test::BuildPlugins(), s.data);
  ASSERT_EQ(r.status, FitStatus::kConverged);
  const double inc_expected = s.sim_config.noise_g / s.sim_config.reference.gravity * 180.0 / M_PI;
  EXPECT_NEAR(r.after_fit.inc.rms / inc_expected, 1.0, 0.25);
  EXPECT_NEAR(r.residual_rms_gravity / s.sim_config.noise_g, 1.0, 0.15);
  EXPECT_NEAR(r.residual_rms_magnetic / s.sim_config.noise_b, 1.0, 0.15);
}

TEST(Fit, ConcurrentFitsOnSharedPluginsGiveIdenticalResults) {
  Stand s = MakeStand(9);
  const FitResult serial = Fit(s.fit, test::BuildPlugins(), s.data);
  std::vector<FitResult> results(4);
  std::vector<std::thread> threads;
  for (size_t t = 0; t < results.size(); ++t)
    threads.emplace_back([&, t] { results[t] = Fit(s.fit, test::BuildPlugins(), s.data); });
  for (auto& t : threads) t.join();
  for (const auto& r : results) EXPECT_EQ(r.final_params, serial.final_params);
}

TEST(Fit, TooFewStationsIsADataError) {
  Stand s;
  s.sim_config = test::StandConfig("linear21", {}, 2);
  s.sim_config.schedule.kind = ScheduleKind::kRandom;
  s.sim_config.schedule.count = 3;  // 18 residuals < 21 coefficients
  s.sim = Simulate(s.sim_config, test::BuildPlugins());
  EXPECT_THROW(Fit(test::FitConfigFor(s.sim_config), test::BuildPlugins(), std::make_shared<Dataset>(s.sim.data)),
               DataError);
}

}  // namespace
}  // namespace incal
