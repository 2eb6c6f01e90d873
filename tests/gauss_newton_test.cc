// The gauss-newton solver plugin through the solver interface and through
// fits: a poor start reaches the same optimum, the iteration limit is "not
// converged", unknown and bad options are config errors.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "base/errors.h"
#include "fit/fit.h"
#include "plugin_host/model.h"
#include "plugin_host/solver.h"
#include "problem/least_squares_problem.h"
#include "problem/reference_objective.h"
#include "test_support.h"

namespace incal {
namespace {

TEST(GaussNewton, ConvergesFromPoorStartToTheSameOptimum) {
  test::SimulatedStand s = test::MakeStand();
  const FitResult ref = Fit(s.fit, test::BuildPlugins(), s.data);
  ASSERT_EQ(ref.status, FitStatus::kConverged);
  // Same problem through the solver interface, from a start far off: scales
  // 30% off, biases of 5% of the field, angles of 3 degrees.
  Model model(test::BuildPlugins().Find(INCAL_PLUGIN_MODEL, "linear21"), {}, "t");
  auto objective = MakeReferenceObjective(*s.data, s.fit.reference, {}, true, true);
  std::vector<size_t> all(s.data->size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = i;
  std::vector<double> start = ref.prepared.initial;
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
    EXPECT_NEAR(x[i], ref.assessment.final_params[i], 1e-6 * *ref.coefficients[i].sigma) << ref.coefficients[i].name;
}

TEST(GaussNewton, StopsAtMaxIterationsAsNotConverged) {
  test::SimulatedStand s = test::MakeStand();
  s.fit.solver.options = {{"max_iterations", "1"}};
  const FitResult r = Fit(s.fit, test::BuildPlugins(), s.data);
  EXPECT_EQ(r.status, FitStatus::kNotConverged) << r.status_message;
  EXPECT_EQ(r.solve.iterations, 1);
  EXPECT_EQ(r.ExitCode(), kExitNotConverged);
}

TEST(GaussNewton, RejectsUnknownAndBadOptions) {
  test::SimulatedStand s = test::MakeStand();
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

}  // namespace
}  // namespace incal
