// The robust objective: 1/2 |r|^2 equals the robust cost 1/2 sum rho(|f|^2)
// computed independently from the plain residuals, and its Jacobian matches
// central differences.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "problem/least_squares_problem.h"
#include "problem/objective.h"
#include "problem/reference_objective.h"
#include "problem/robust_covariance.h"
#include "problem/robust_objective.h"
#include "test_support.h"

namespace incal {
namespace {

struct RobustSetup {
  Simulation sim;
  std::unique_ptr<Model> model;
  std::unique_ptr<Objective> plain, robust;
  std::vector<size_t> stations;
};

RobustSetup Make(const std::string& kind, double a) {
  RobustSetup s;
  SimulationConfig sc = test::StandConfig("linear21", {}, 6);
  sc.schedule.kind = ScheduleKind::kRandom;
  sc.schedule.count = 40;
  sc.outliers = 5;
  s.sim = Simulate(sc, test::BuildPlugins());
  s.model = std::make_unique<Model>(test::BuildPlugins().Find(INCAL_PLUGIN_MODEL, "linear21"), OptionList{}, "t");
  s.plain = MakeReferenceObjective(s.sim.data, sc.reference, {}, true, true);
  LossSpec loss;
  EXPECT_TRUE(FromString(kind, &loss.kind)) << kind;
  s.robust = MakeRobustObjective(*s.plain, loss, {a, a});
  for (size_t i = 0; i < s.sim.data.size(); ++i) s.stations.push_back(i);
  return s;
}

double Rho(const std::string& kind, double s, double a) {
  if (kind == "huber") return s <= a * a ? s : 2 * a * std::sqrt(s) - a * a;
  return a * a * std::log(1 + s / (a * a));
}

class RobustObjective : public testing::TestWithParam<std::string> {};

TEST_P(RobustObjective, CostIsTheRobustCostOfThePlainResiduals) {
  const double a = 3e-4;  // in relative residual units: ~3 noise sigmas of the gravity triad
  RobustSetup s = Make(GetParam(), a);
  ParameterMap map = ParameterMap::AllFree(s.sim.truth);
  LeastSquaresProblem plain(s.sim.data, *s.model, *s.plain, s.stations, map);
  LeastSquaresProblem robust(s.sim.data, *s.model, *s.robust, s.stations, map);
  std::vector<double> rp(plain.num_residuals()), rr(robust.num_residuals());
  plain.Residuals(s.sim.truth.data(), rp.data());
  robust.Residuals(s.sim.truth.data(), rr.data());
  double expected = 0, got = 0, plain_cost = 0;
  for (size_t b = 0; b < rp.size() / 3; ++b) {
    double sq = 0;
    for (int k = 0; k < 3; ++k) sq += rp[3 * b + k] * rp[3 * b + k];
    expected += Rho(GetParam(), sq, a);
    plain_cost += sq;
  }
  for (double v : rr) got += v * v;
  EXPECT_NEAR(got, expected, 1e-12 * expected);
  EXPECT_LT(got, 0.5 * plain_cost);  // the outliers are down-weighted
}

TEST_P(RobustObjective, JacobianMatchesCentralDifferences) {
  RobustSetup s = Make(GetParam(), 3e-4);
  ParameterMap map = ParameterMap::AllFree(s.sim.truth);
  LeastSquaresProblem p(s.sim.data, *s.model, *s.robust, s.stations, map);
  // The robust residual curves on the scale of the loss (3e-4), so the
  // helper's step (relative to each coefficient) keeps well inside it.
  test::ExpectJacobianMatchesCentralDifferences(p, s.sim.truth, 1e-5);
}

// The loss's derivatives, which the robust covariance uses, against central
// differences of rho itself, below and above the scale.
TEST_P(RobustObjective, LossDerivativesMatchCentralDifferences) {
  LossKind kind;
  ASSERT_TRUE(FromString(GetParam(), &kind));
  const double a = 3e-4, a2 = a * a;
  for (double s : {0.2 * a2, 0.9 * a2, 1.5 * a2, 10 * a2, 1e4 * a2}) {
    const double h = 1e-5 * s;
    const LossValue v = EvaluateLoss(kind, s, a2), p = EvaluateLoss(kind, s + h, a2), m = EvaluateLoss(kind, s - h, a2);
    EXPECT_NEAR(v.rho, Rho(GetParam(), s, a), 1e-14 * v.rho) << s / a2;
    EXPECT_NEAR(v.d1, (p.rho - m.rho) / (2 * h), 1e-7 * v.d1) << s / a2;
    EXPECT_NEAR(v.d2, (p.d1 - m.d1) / (2 * h), 1e-6 * std::fabs(v.d2) + 1e-12 / a2) << s / a2;
  }
}

INSTANTIATE_TEST_SUITE_P(Losses, RobustObjective, testing::Values("huber", "cauchy"));

// Without a loss, Huber's M-estimator covariance is the plain formula
// exactly for one residual group (a = 1, b = RSS / (n - h)).
TEST(RobustCovariance, WithoutALossItIsThePlainCovarianceForOneGroup) {
  SimulationConfig sc = test::StandConfig("linear21", {}, 8);
  const Simulation sim = Simulate(sc, test::BuildPlugins());
  Model model(test::BuildPlugins().Find(INCAL_PLUGIN_MODEL, "linear21"), OptionList{}, "t");
  model.RestrictTriads(INCAL_TRIAD_BIT(INCAL_TRIAD_GRAVITY));
  const auto objective = MakeReferenceObjective(sim.data, sc.reference, {}, true, false);
  std::vector<size_t> stations(sim.data.size());
  for (size_t i = 0; i < stations.size(); ++i) stations[i] = i;
  ParameterMap map = ParameterMap::AllFree(sim.truth);
  for (size_t i = 0; i < sim.truth.size(); ++i)
    if (model.group(i) != INCAL_GROUP_GRAVITY) map.Fix(i);
  LeastSquaresProblem p(sim.data, model, *objective, stations, map);
  const std::vector<double> x = map.ToFree(sim.truth);
  const Uncertainty plain = EstimateUncertainty(p.NormalEquationsByGroup(x.data()));
  const Uncertainty robust = EstimateRobustUncertainty(p, x.data(), LossKind::kNone, {1.0});
  ASSERT_TRUE(plain.valid && robust.valid);
  for (Eigen::Index i = 0; i < plain.sigma.size(); ++i) EXPECT_NEAR(robust.sigma[i], plain.sigma[i], 1e-10 * plain.sigma[i]);
  EXPECT_NEAR(robust.group_sigma[0], plain.group_sigma[0], 1e-10 * plain.group_sigma[0]);
}

}  // namespace
}  // namespace incal
