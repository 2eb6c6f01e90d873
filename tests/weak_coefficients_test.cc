// Coefficients the data do not determine usefully are named as weak from
// what their sigmas mean physically, even when the Jacobian has full rank.
#include <gtest/gtest.h>

#include "base/errors.h"
#include "fit/weak_coefficients.h"
#include "test_support.h"

namespace incal {
namespace {

FitResult FitSimulated(const SimulationConfig& sc, const Simulation& sim) {
  FitConfig fc = test::FitConfigFor(sc);
  return Fit(fc, test::BuildPlugins(), std::make_shared<Dataset>(sim.data));
}

bool Named(const FitResult& r, const std::string& name) {
  for (const auto& c : r.coefficients)
    if (c.name == name) return c.weak;
  return false;
}

TEST(WeakCoefficients, FourStationsAtOneInclinationNameTheScaleTheyCannotSee) {
  // Full rank, modest condition number, but sigma(K_Gz) is far beyond any
  // useful scale: the z accelerometer sees one value only.
  SimulationConfig sc = test::StandConfig("linear21", {}, 11);
  sc.schedule.inc_deg = {60};
  sc.schedule.tf_deg = {0, 90, 180, 270};
  sc.schedule.azi_deg = {30};
  const FitResult r = FitSimulated(sc, Simulate(sc, test::BuildPlugins()));
  ASSERT_EQ(r.assessment.identifiability.rank, r.assessment.free_names.size()) << "the rank check alone would pass";
  EXPECT_EQ(r.status, FitStatus::kFailed) << r.status_message;
  EXPECT_EQ(r.ExitCode(), kExitNotConverged);
  EXPECT_TRUE(Named(r, "K_Gz")) << r.status_message;
  EXPECT_NE(r.status_message.find("K_Gz"), std::string::npos) << r.status_message;
  // Reported with their sigmas (unlike a rank deficiency), so a user sees how large.
  for (const auto& c : r.coefficients) EXPECT_TRUE(c.sigma.has_value()) << c.name;
}

TEST(WeakCoefficients, HighOrderPolynomialOnAHalfToolfaceStandIsWeak) {
  // 45 coefficients (order 5) from toolfaces 0..135 only. Before the
  // physical check this passed as "rank 45" and extrapolated to tens of
  // degrees on a full stand.
  SimulationConfig sc = test::StandConfig("polynomial", {{"order", "5"}}, 12);
  sc.schedule.tf_deg = {0, 45, 90, 135};
  const Simulation sim = Simulate(sc, test::BuildPlugins());
  const FitResult r = FitSimulated(sc, sim);
  ASSERT_EQ(r.coefficients.size(), 45u);
  EXPECT_EQ(r.ExitCode(), kExitNotConverged) << r.status_message;
  EXPECT_FALSE(r.assessment.weak_by_sigma.empty()) << r.status_message;
  // The same model on the full stand is well determined: the check is not
  // simply against the coefficient count.
  SimulationConfig full = sc;
  full.schedule.tf_deg = {0, 45, 90, 135, 180, 225, 270, 315};
  const FitResult ok = FitSimulated(full, Simulate(full, test::BuildPlugins()));
  EXPECT_EQ(ok.ExitCode(), 0) << ok.status_message;
}

TEST(WeakCoefficients, LimitsAreConfigurableAndAllowWeakFixesThem) {
  SimulationConfig sc = test::StandConfig("linear21", {}, 13);
  const Simulation sim = Simulate(sc, test::BuildPlugins());
  FitConfig fc = test::FitConfigFor(sc);
  ASSERT_EQ(Fit(fc, test::BuildPlugins(), std::make_shared<Dataset>(sim.data)).ExitCode(), 0);
  // A limit below the achieved sigmas (noise 1e-4 g over 224 stations gives
  // bias sigmas of ~1e-5 g) names the accelerometer biases.
  fc.weak_limits.bias = 1e-7;
  const FitResult strict = Fit(fc, test::BuildPlugins(), std::make_shared<Dataset>(sim.data));
  EXPECT_EQ(strict.ExitCode(), kExitNotConverged);
  EXPECT_TRUE(Named(strict, "B_Gx"));
  EXPECT_FALSE(Named(strict, "K_Gx"));
  fc.allow_weak = true;
  const FitResult fixed = Fit(fc, test::BuildPlugins(), std::make_shared<Dataset>(sim.data));
  EXPECT_EQ(fixed.ExitCode(), 0) << fixed.status_message;
  EXPECT_FALSE(fixed.assessment.fixed_weak.empty());
  for (const auto& n : fixed.assessment.fixed_weak) EXPECT_EQ(n.rfind("B_", 0), 0u) << n;
}

TEST(WeakCoefficients, TemperatureTermsAreJudgedOverTheTemperatureSpan) {
  CoefficientTable t;
  t.names = {"K", "K@T1"};
  t.groups = {INCAL_GROUP_GRAVITY, INCAL_GROUP_GRAVITY};
  t.kinds = {INCAL_KIND_SCALE, INCAL_KIND_SCALE};
  t.axes = {0, 0};
  const ParameterMap map = ParameterMap::AllFree({1.0, 0.0});
  Eigen::VectorXd sigma(2);
  sigma << 1e-4, 2e-4;  // per degree C: 2e-4 * 40 C = 0.8% of the scale
  const ReferenceField ref;
  EXPECT_TRUE(FindWeakCoefficients(t, map, sigma, {1.0, 0.0}, 1, ref, WeakLimits(), 40.0).empty());
  const auto weak = FindWeakCoefficients(t, map, sigma, {1.0, 0.0}, 1, ref, WeakLimits(), 60.0);  // 1.2%
  ASSERT_EQ(weak.size(), 1u);
  EXPECT_EQ(weak[0].index, 1u);
  EXPECT_NEAR(weak[0].excess, 1.2, 1e-9);
}

}  // namespace
}  // namespace incal
