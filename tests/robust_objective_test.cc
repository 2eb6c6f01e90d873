// The robust objective: 1/2 |r|^2 equals the robust cost 1/2 sum rho(|f|^2)
// computed independently from the plain residuals, and its Jacobian matches
// central differences.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "incal/least_squares_problem.h"
#include "incal/objective.h"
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
  sc.schedule.kind = "random";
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

class RobustObjectiveTest : public testing::TestWithParam<std::string> {};

TEST_P(RobustObjectiveTest, CostIsTheRobustCostOfThePlainResiduals) {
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

TEST_P(RobustObjectiveTest, JacobianMatchesCentralDifferences) {
  RobustSetup s = Make(GetParam(), 3e-4);
  ParameterMap map = ParameterMap::AllFree(s.sim.truth);
  LeastSquaresProblem p(s.sim.data, *s.model, *s.robust, s.stations, map);
  // The robust residual curves on the scale of the loss (3e-4), so the
  // helper's step (relative to each coefficient) keeps well inside it.
  test::ExpectJacobianMatchesCentralDifferences(p, s.sim.truth, 1e-5);
}

INSTANTIATE_TEST_SUITE_P(Losses, RobustObjectiveTest, testing::Values("huber", "cauchy"));

}  // namespace
}  // namespace incal
