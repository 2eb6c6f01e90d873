// The problem the solvers see: dense Jacobian against finite differences of
// the residuals, normal equations against J^T J of the dense Jacobian, and
// fixed coefficients leaving their columns out.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include <gtest/gtest.h>

#include "problem/least_squares_problem.h"
#include "problem/normal_equations_kernel.h"
#include "problem/objective.h"
#include "problem/reference_objective.h"
#include "test_support.h"

namespace incal {
namespace {

struct ProblemSetup {
  Simulation sim;
  std::unique_ptr<Model> model;
  std::unique_ptr<Objective> objective;
  std::vector<size_t> stations;
};

ProblemSetup Make(size_t stations = 30) {
  ProblemSetup s;
  SimulationConfig sc = test::StandConfig("linear21", {}, 3);
  sc.schedule.kind = ScheduleKind::kRandom;
  sc.schedule.count = stations;
  s.sim = Simulate(sc, test::BuildPlugins());
  s.model = std::make_unique<Model>(test::BuildPlugins().Find(INCAL_PLUGIN_MODEL, "linear21"), OptionList{}, "t");
  s.objective = MakeReferenceObjective(s.sim.data, sc.reference, {}, true, true);
  for (size_t i = 0; i < s.sim.data.size(); i += 2) s.stations.push_back(i);  // a subset, not all
  return s;
}

TEST(LeastSquaresProblem, NormalEquationsEqualDenseJacobianProducts) {
  ProblemSetup s = Make();
  ParameterMap map = ParameterMap::AllFree(s.sim.truth);
  map.Fix(20);  // Qr6
  map.Fix(3);   // B_Gx
  LeastSquaresProblem p(s.sim.data, *s.model, *s.objective, s.stations, map);
  ASSERT_EQ(p.num_parameters(), 19u);
  ASSERT_EQ(p.num_residuals(), 6 * s.stations.size());
  std::vector<double> x = map.ToFree(s.sim.truth);
  x[0] *= 1.001;  // away from the optimum so J^T r is not ~0
  const size_t m = p.num_residuals(), P = p.num_parameters();
  std::vector<double> r(m), jac(m * P), r2(m);
  p.Jacobian(x.data(), r.data(), jac.data());
  p.Residuals(x.data(), r2.data());
  EXPECT_EQ(r, r2);
  Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(jac.data(), m, P);
  Eigen::Map<Eigen::VectorXd> rv(r.data(), m);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(P, P);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(P);
  double rss = 0;
  for (const auto& g : p.NormalEquationsByGroup(x.data())) {
    A += g.jtj;
    b += g.jtr;
    rss += g.rss;
  }
  const Eigen::MatrixXd A_dense = J.transpose() * J;
  EXPECT_LE((A - A_dense).norm(), 1e-12 * A_dense.norm());
  EXPECT_LE((b - J.transpose() * rv).norm(), 1e-12 * (J.transpose() * rv).norm() + 1e-300);
  EXPECT_NEAR(rss, rv.squaredNorm(), 1e-12 * rss);
}

// Summed over chunks of stations (several here), on any number of threads,
// the normal equations are J^T J and J^T r; a repeated x gives the kept
// result, another x a new one.
TEST(LeastSquaresProblem, ChunkedNormalEquationsEqualDenseProductsOnAnyThreads) {
  ProblemSetup s = Make(40000);  // 20 000 fit stations: three chunks
  const ParameterMap map = ParameterMap::AllFree(s.sim.truth);
  std::vector<double> x = map.ToFree(s.sim.truth), y = x;
  x[2] *= 1.002;
  y[5] += 1e-3;
  LeastSquaresProblem dense(s.sim.data, *s.model, *s.objective, s.stations, map);
  const size_t m = dense.num_residuals(), P = dense.num_parameters();
  std::vector<double> r(m), jac(m * P);
  dense.Jacobian(x.data(), r.data(), jac.data());
  Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(jac.data(), m, P);
  Eigen::Map<Eigen::VectorXd> rv(r.data(), m);
  const Eigen::MatrixXd A_dense = J.transpose() * J;
  const Eigen::VectorXd b_dense = J.transpose() * rv;
  auto sum = [](const std::vector<GroupNormalEquations>& ne, Eigen::MatrixXd* A, Eigen::VectorXd* b) {
    *A = ne[0].jtj, *b = ne[0].jtr;
    for (size_t k = 1; k < ne.size(); ++k) *A += ne[k].jtj, *b += ne[k].jtr;
  };
  std::vector<GroupNormalEquations> first;
  for (int threads : {1, 2, 3}) {
    LeastSquaresProblem p(s.sim.data, *s.model, *s.objective, s.stations, map);
    p.set_threads(threads);
    const std::vector<GroupNormalEquations> ne = p.NormalEquationsByGroup(x.data());
    Eigen::MatrixXd A;
    Eigen::VectorXd b;
    sum(ne, &A, &b);
    EXPECT_LE((A - A_dense).norm(), 1e-12 * A_dense.norm()) << threads;
    EXPECT_LE((b - b_dense).norm(), 1e-12 * b_dense.norm()) << threads;
    size_t rows = 0;
    for (const auto& g : ne) rows += g.rows;
    EXPECT_EQ(rows, m);
    if (first.empty()) first = ne;
    for (size_t k = 0; k < ne.size(); ++k) {  // to the bit
      EXPECT_TRUE(ne[k].jtj == first[k].jtj) << threads;
      EXPECT_TRUE(ne[k].jtr == first[k].jtr) << threads;
      EXPECT_EQ(ne[k].rss, first[k].rss) << threads;
    }
    // Another x, then x again: each as computed afresh.
    LeastSquaresProblem fresh(s.sim.data, *s.model, *s.objective, s.stations, map);
    const std::vector<GroupNormalEquations> at_y = p.NormalEquationsByGroup(y.data());
    EXPECT_FALSE(at_y[0].jtr == ne[0].jtr);
    EXPECT_TRUE(at_y[0].jtr == fresh.NormalEquationsByGroup(y.data())[0].jtr);
    EXPECT_TRUE(p.NormalEquationsByGroup(x.data())[1].jtj == ne[1].jtj);
  }
}

TEST(LeastSquaresProblem, NormalEquationsKernelGivesTheSameBitsOnEveryPath) {
  // The AVX2 kernel (where the CPU has it) must add the same products in
  // the same order as the portable one: the same bits, on every size it
  // specialises, the dynamic sizes beyond, and blocks of any length.
  if (!internal::NormalEquationsUseAvx2()) GTEST_LOG_(INFO) << "no AVX2 here: both calls take the portable path";
  std::mt19937_64 rng(17);
  std::normal_distribution<double> normal;
  for (size_t nc = 1; nc <= 19; ++nc)
    for (size_t rows : {1, 2, 3, 7, 768}) {
      std::vector<double> J(rows * nc), r(rows);
      for (double& v : J) v = normal(rng) * std::pow(10.0, static_cast<int>(rng() % 7) - 3);
      for (double& v : r) v = normal(rng);
      Eigen::MatrixXd A0 = Eigen::MatrixXd::Random(nc, nc);
      A0 = (A0 * A0.transpose()).eval();
      const Eigen::VectorXd b0 = Eigen::VectorXd::Random(nc);
      Eigen::MatrixXd A1 = A0, A2 = A0;
      Eigen::VectorXd b1 = b0, b2 = b0;
      internal::AccumulateNormalEquations(J.data(), r.data(), rows, nc, A1, b1);
      internal::AccumulateNormalEquationsPortable(J.data(), r.data(), rows, nc, A2, b2);
      ASSERT_EQ(std::memcmp(A1.data(), A2.data(), nc * nc * sizeof(double)), 0) << nc << " columns, " << rows << " rows";
      ASSERT_EQ(std::memcmp(b1.data(), b2.data(), nc * sizeof(double)), 0) << nc << " columns, " << rows << " rows";
      // And both are J^T J and J^T r.
      const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> Jm(J.data(), rows, nc);
      const Eigen::MatrixXd expect = A0 + Jm.transpose() * Jm;
      EXPECT_LT((A1 - expect).norm(), 1e-12 * (1 + expect.norm())) << nc << " columns, " << rows << " rows";
    }
}

TEST(LeastSquaresProblem, DenseJacobianMatchesFiniteDifferencesOfResiduals) {
  ProblemSetup s = Make();
  ParameterMap map = ParameterMap::AllFree(s.sim.truth);
  LeastSquaresProblem p(s.sim.data, *s.model, *s.objective, s.stations, map);
  test::ExpectJacobianMatchesCentralDifferences(p, map.ToFree(s.sim.truth), 1e-6);
}

}  // namespace
}  // namespace incal

namespace incal {
namespace {

// The temperature-expanded Jacobian [J, J dT, J dT^2] against central
// differences, with stations at several temperatures.
TEST(LeastSquaresProblem, TemperatureTermsJacobianMatchesFiniteDifferences) {
  SimulationConfig sc = test::StandConfig("linear21", {}, 21);
  sc.schedule.kind = ScheduleKind::kRandom;
  sc.schedule.count = 20;
  sc.temperature.values_c = {-10, 30, 90};
  sc.temperature.order = 2;
  const Simulation sim = Simulate(sc, test::BuildPlugins());
  ASSERT_EQ(sim.truth.size(), 63u);
  Model model(test::BuildPlugins().Find(INCAL_PLUGIN_MODEL, "linear21"), OptionList{}, "t");
  auto objective = MakeReferenceObjective(sim.data, sc.reference, {}, true, true);
  TemperatureTerms terms({2, 25.0}, sim.data.temp, model.num_parameters());
  std::vector<size_t> stations(sim.data.size());
  for (size_t i = 0; i < stations.size(); ++i) stations[i] = i;
  LeastSquaresProblem p(sim.data, model, *objective, stations, ParameterMap::AllFree(sim.truth), &terms);
  const size_t m = p.num_residuals();
  // Residuals at the truth are noise only: the model reproduces the data.
  std::vector<double> r(m);
  p.Residuals(sim.truth.data(), r.data());
  double rss = 0;
  for (double v : r) rss += v * v;
  EXPECT_LT(std::sqrt(rss / m), 3e-4);
  test::ExpectJacobianMatchesCentralDifferences(p, sim.truth, 1e-6);
}

}  // namespace
}  // namespace incal
