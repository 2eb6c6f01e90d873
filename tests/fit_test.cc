// Fits through the library API: rank deficiency, fixed coefficients,
// holdout, statistics, concurrent fits, too few stations.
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

using test::MakeStand;

TEST(Fit, RankDeficientStandIsReportedWithTheCoefficientsNamed) {
  // Every station at one stand position: most coefficients are not determined.
  test::SimulatedStand s;
  s.sim_config = test::StandConfig("linear21", {}, 2);
  s.sim_config.schedule.inc_deg = {60};
  s.sim_config.schedule.tf_deg = {30};
  s.sim_config.schedule.azi_deg = {45};
  s.sim_config.schedule.repeat = 40;
  s.sim = Simulate(s.sim_config, test::BuildPlugins());
  const FitResult r = Fit(test::FitConfigFor(s.sim_config), test::BuildPlugins(), std::make_shared<Dataset>(s.sim.data));
  EXPECT_EQ(r.status, FitStatus::kFailed);
  EXPECT_EQ(r.ExitCode(), kExitNotConverged);
  EXPECT_LT(r.assessment.identifiability.rank, 21u);
  EXPECT_FALSE(r.assessment.identifiability.weak.empty());
  EXPECT_NE(r.status_message.find("rank-deficient"), std::string::npos) << r.status_message;
  for (const auto& c : r.coefficients) EXPECT_FALSE(c.sigma.has_value()) << c.name;
}

TEST(Fit, FixedCoefficientsAndGroupsStayAtNominal) {
  test::SimulatedStand s = MakeStand();
  s.fit.fixed = {"Qr6", "alignment"};
  const FitResult r = Fit(s.fit, test::BuildPlugins(), s.data);
  ASSERT_EQ(r.status, FitStatus::kConverged);
  EXPECT_EQ(r.assessment.free_names.size(), 18u);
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
  test::SimulatedStand s = MakeStand();
  s.fit.holdout.kind = HoldoutSpec::kEvery;
  s.fit.holdout.every = 4;
  const FitResult r = Fit(s.fit, test::BuildPlugins(), s.data);
  ASSERT_EQ(r.status, FitStatus::kConverged);
  EXPECT_EQ(r.prepared.holdout_stations, s.data->size() / 4);
  EXPECT_EQ(r.prepared.fit_stations + r.prepared.holdout_stations, s.data->size());
  EXPECT_EQ(r.evaluation.after_holdout.inc.n, r.prepared.holdout_stations);
  // Held-out errors after calibration are of the same order as fitted ones
  // and far below the uncalibrated ones.
  EXPECT_LT(r.evaluation.after_holdout.azi.rms, 0.5 * r.evaluation.before_holdout.azi.rms);
  EXPECT_LT(r.evaluation.after_holdout.inc.rms, 3.0 * r.evaluation.after_fit.inc.rms);
}

TEST(Fit, CalibratedAnglesMatchNoiseLevel) {
  // With noise sigma_g per axis, inclination error ~ sigma_g / G rad.
  test::SimulatedStand s = MakeStand(4);
  const FitResult r = Fit(s.fit, test::BuildPlugins(), s.data);
  ASSERT_EQ(r.status, FitStatus::kConverged);
  const double inc_expected = s.sim_config.noise_g / s.sim_config.reference.gravity * 180.0 / M_PI;
  EXPECT_NEAR(r.evaluation.after_fit.inc.rms / inc_expected, 1.0, 0.25);
  EXPECT_NEAR(r.evaluation.residual_rms_gravity / s.sim_config.noise_g, 1.0, 0.15);
  EXPECT_NEAR(r.evaluation.residual_rms_magnetic / s.sim_config.noise_b, 1.0, 0.15);
}

TEST(Fit, ConcurrentFitsOnSharedPluginsGiveIdenticalResults) {
  test::SimulatedStand s = MakeStand(9);
  const FitResult serial = Fit(s.fit, test::BuildPlugins(), s.data);
  std::vector<FitResult> results(4);
  std::vector<std::thread> threads;
  for (size_t t = 0; t < results.size(); ++t)
    threads.emplace_back([&, t] { results[t] = Fit(s.fit, test::BuildPlugins(), s.data); });
  for (auto& t : threads) t.join();
  for (const auto& r : results) EXPECT_EQ(r.assessment.final_params, serial.assessment.final_params);
}

TEST(Fit, TooFewStationsIsADataError) {
  test::SimulatedStand s;
  s.sim_config = test::StandConfig("linear21", {}, 2);
  s.sim_config.schedule.kind = ScheduleKind::kRandom;
  s.sim_config.schedule.count = 3;  // 18 residuals < 21 coefficients
  s.sim = Simulate(s.sim_config, test::BuildPlugins());
  EXPECT_THROW(Fit(test::FitConfigFor(s.sim_config), test::BuildPlugins(), std::make_shared<Dataset>(s.sim.data)),
               DataError);
}

}  // namespace
}  // namespace incal
