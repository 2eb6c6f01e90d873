// Stepwise (the traditional method) against joint (the founding method).
#include <cmath>

#include <gtest/gtest.h>

#include "base/errors.h"
#include "fit/fit.h"
#include "test_support.h"

namespace incal {
namespace {

FitResult FitStrategy(const SimulationConfig& sc, const Simulation& sim, const std::string& strategy,
                      const HoldoutSpec& holdout = {}) {
  FitConfig fc = test::FitConfigFor(sc);
  EXPECT_TRUE(FromString(strategy, &fc.strategy)) << strategy;
  fc.holdout = holdout;
  return Fit(fc, test::BuildPlugins(), std::make_shared<Dataset>(sim.data));
}

// On a balanced grid (every toolface at every inclination and azimuth) the
// per-sensor lines are uncorrelated with the other coefficients, so the
// stepwise steps separate, provided there is no misalignment for the
// magnetometer's non-orthogonality step to absorb (with Qr = 0 truth; see
// docs/decisions.md for what happens otherwise).
TEST(Strategy, BothRecoverTheTruthOnABalancedSchedule) {
  for (unsigned long seed : {31ul, 33ul}) {
    SimulationConfig sc = test::StandConfig("linear21", {}, seed);
    sc.values = {{"Qr4", 0.0}, {"Qr5", 0.0}, {"Qr6", 0.0}};
    const Simulation sim = Simulate(sc, test::BuildPlugins());
    for (const char* strategy : {"joint", "stepwise"}) {
      const FitResult r = FitStrategy(sc, sim, strategy);
      ASSERT_EQ(r.status, FitStatus::kConverged) << strategy << ": " << r.status_message;
      for (size_t i = 0; i < r.coefficients.size(); ++i)
        EXPECT_LT(std::fabs(r.coefficients[i].value - sim.truth[i]), 4 * *r.coefficients[i].sigma)
            << strategy << " seed " << seed << " " << r.coefficients[i].name;
    }
  }
}

// Few azimuths and irregular toolfaces: the steps are correlated and the
// errors of early steps carry over; the joint fit is at least as good on
// held-out angles (here: strictly better on each).
TEST(Strategy, JointAtLeastAsGoodOnHeldOutAnglesOnAnUnbalancedSchedule) {
  for (unsigned long seed : {32ul, 34ul}) {
    SimulationConfig sc = test::StandConfig("linear21", {}, seed);
    sc.schedule.inc_deg = {20, 45, 70, 95, 120};
    sc.schedule.azi_deg = {30, 75};
    sc.schedule.tf_deg = {17, 101, 163, 242, 299, 331};
    const Simulation sim = Simulate(sc, test::BuildPlugins());
    HoldoutSpec holdout;
    holdout.kind = HoldoutSpec::kEvery;
    holdout.every = 4;
    const FitResult joint = FitStrategy(sc, sim, "joint", holdout);
    const FitResult stepwise = FitStrategy(sc, sim, "stepwise", holdout);
    ASSERT_EQ(joint.status, FitStatus::kConverged);
    ASSERT_EQ(stepwise.status, FitStatus::kConverged);
    EXPECT_LE(joint.evaluation.after_holdout.inc.rms, stepwise.evaluation.after_holdout.inc.rms) << seed;
    EXPECT_LE(joint.evaluation.after_holdout.tf.rms, stepwise.evaluation.after_holdout.tf.rms) << seed;
    EXPECT_LE(joint.evaluation.after_holdout.azi.rms, stepwise.evaluation.after_holdout.azi.rms) << seed;
    EXPECT_LE(joint.solve.cost_final,
              stepwise.solve.cost_final);  // joint minimises the same cost over all coefficients
  }
}

TEST(Strategy, StepwiseHasNoMeaningForAFullMatrix) {
  const SimulationConfig sc = test::StandConfig("full-matrix", {}, 35);
  const Simulation sim = Simulate(sc, test::BuildPlugins());
  try {
    FitStrategy(sc, sim, "stepwise");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("use strategy: joint"), std::string::npos) << e.what();
  }
}

TEST(Strategy, StepwiseCoversPolynomialAndTemperatureTerms) {
  SimulationConfig sc = test::StandConfig("polynomial", {{"order", "3"}}, 36);
  sc.values = {{"Qr4", 0.0}, {"Qr5", 0.0}, {"Qr6", 0.0}};
  sc.temperature.values_c = {5, 45, 85};
  sc.temperature.order = 1;
  const Simulation sim = Simulate(sc, test::BuildPlugins());
  FitConfig fc = test::FitConfigFor(sc);
  fc.strategy = Strategy::kStepwise;
  fc.temperature = {1, 25.0};
  const FitResult r = Fit(fc, test::BuildPlugins(), std::make_shared<Dataset>(sim.data));
  EXPECT_EQ(r.status, FitStatus::kConverged) << r.status_message;
  EXPECT_EQ(r.coefficients.size(), 66u);
}

TEST(AllowWeak, FixesTheTemperatureTermsASingleTemperatureCannotDetermine) {
  SimulationConfig sc = test::StandConfig("linear21", {}, 37);
  sc.temperature.values_c = {40};  // one temperature: p0 and p1 are not separable
  const Simulation sim = Simulate(sc, test::BuildPlugins());
  FitConfig fc = test::FitConfigFor(sc);
  fc.temperature = {1, 25.0};
  const FitResult plain = Fit(fc, test::BuildPlugins(), std::make_shared<Dataset>(sim.data));
  EXPECT_EQ(plain.status, FitStatus::kFailed);
  EXPECT_EQ(plain.ExitCode(), kExitNotConverged);
  fc.allow_weak = true;
  const FitResult r = Fit(fc, test::BuildPlugins(), std::make_shared<Dataset>(sim.data));
  EXPECT_EQ(r.status, FitStatus::kConverged) << r.status_message;
  EXPECT_EQ(r.ExitCode(), 0);
  ASSERT_EQ(r.assessment.fixed_weak.size(), 21u);
  for (const auto& name : r.assessment.fixed_weak) EXPECT_NE(name.find("@T1"), std::string::npos) << name;
  EXPECT_NE(r.status_message.find("allow_weak"), std::string::npos);
}

// Inclinations only near vertical: the accelerometer's z axis never leaves
// full scale, so its cubic response is not determined.
TEST(AllowWeak, CubicTermsOfAnAxisThatNeverLeavesFullScale) {
  SimulationConfig sc = test::StandConfig("polynomial", {{"order", "3"}}, 5);
  sc.schedule.inc_deg = {2, 6, 10};
  sc.schedule.tf_deg = {0, 90, 180, 270};
  sc.schedule.azi_deg = {0, 90, 180, 270};
  const Simulation sim = Simulate(sc, test::BuildPlugins());
  FitConfig fc = test::FitConfigFor(sc);
  const FitResult plain = Fit(fc, test::BuildPlugins(), std::make_shared<Dataset>(sim.data));
  EXPECT_EQ(plain.ExitCode(), kExitNotConverged);
  bool names_gz = false;
  for (size_t i : plain.assessment.identifiability.weak)
    names_gz |= plain.assessment.free_names[i] == "C2_Gz" || plain.assessment.free_names[i] == "C3_Gz";
  EXPECT_TRUE(names_gz) << plain.status_message;
  fc.allow_weak = true;
  const FitResult r = Fit(fc, test::BuildPlugins(), std::make_shared<Dataset>(sim.data));
  EXPECT_EQ(r.ExitCode(), 0) << r.status_message;
  ASSERT_FALSE(r.assessment.fixed_weak.empty());
  // The rank's null direction (the z accelerometer's cubic response) goes
  // first; then terms whose sigma is physically too large (model.weak_limits):
  // higher-order terms of axes that barely move, never the x and y
  // accelerometer scales, which this stand does determine.
  EXPECT_NE(r.assessment.fixed_weak.front().find("_Gz"), std::string::npos) << r.assessment.fixed_weak.front();
  for (const auto& n : r.assessment.fixed_weak) {
    EXPECT_NE(n, "K_Gx");
    EXPECT_NE(n, "K_Gy");
  }
}

}  // namespace
}  // namespace incal
