#include "fit/invariant_start.h"

#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include "problem/reference_objective.h"

namespace incal {
namespace {

// Per triad: |M (r - c)| = total, M lower-triangular (the gauge of the
// triangular models), c the centre.
struct TriadStart {
  Eigen::Matrix3d M = Eigen::Matrix3d::Identity();
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
};

// L lower-triangular with L^T L = T (T symmetric positive definite): the
// Cholesky factor of T with rows and columns reversed.
bool LowerFactor(const Eigen::Matrix3d& T, Eigen::Matrix3d* L) {
  Eigen::Matrix3d P = Eigen::Matrix3d::Zero();
  P(0, 2) = P(1, 1) = P(2, 0) = 1;
  Eigen::LLT<Eigen::Matrix3d> llt(P * T * P);
  if (llt.info() != Eigen::Success) return false;
  const Eigen::Matrix3d C = llt.matrixL();
  *L = P * C.transpose() * P;
  return true;
}

// Algebraic ellipsoid y^T A y + 2 p^T y + k = 0 through the readings
// (normalised to mean 0, rms 1 for conditioning): the right singular vector
// of the smallest singular value.
bool FitEllipsoid(const std::vector<Eigen::Vector3d>& x, double total, TriadStart* out) {
  if (x.size() < 12) return false;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& v : x) mean += v / static_cast<double>(x.size());
  double rms = 0;
  for (const auto& v : x) rms += (v - mean).squaredNorm() / x.size();
  rms = std::sqrt(rms);
  if (!(rms > 0)) return false;
  Eigen::MatrixXd D(x.size(), 10);
  for (size_t i = 0; i < x.size(); ++i) {
    const Eigen::Vector3d y = (x[i] - mean) / rms;
    D.row(i) << y[0] * y[0], y[1] * y[1], y[2] * y[2], 2 * y[0] * y[1], 2 * y[0] * y[2], 2 * y[1] * y[2], 2 * y[0],
        2 * y[1], 2 * y[2], 1.0;
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(D, Eigen::ComputeFullV);
  const Eigen::VectorXd s = svd.singularValues();
  // A second small singular value: the readings do not determine one ellipsoid.
  if (!(s[8] > 1e-6 * s[0])) return false;
  Eigen::VectorXd v = svd.matrixV().col(9);
  Eigen::Matrix3d A;
  A << v[0], v[3], v[4], v[3], v[1], v[5], v[4], v[5], v[2];
  if (A.trace() < 0) v = -v, A = -A;
  const Eigen::Vector3d p(v[6], v[7], v[8]);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(A);
  if (!(eig.eigenvalues().minCoeff() > 0)) return false;
  const Eigen::Vector3d y0 = -A.ldlt().solve(p);
  const double rhs = p.dot(-y0) - v[9];  // (y - y0)^T A (y - y0) = rhs
  if (!(rhs > 0)) return false;
  out->c = mean + rms * y0;
  const Eigen::Matrix3d T = A / rhs / (rms * rms) * total * total;
  return LowerFactor(T, &out->M);
}

// |r - c|^2 = 2 c.r + k, linear in (c, k): a centre and one scale.
bool FitSphere(const std::vector<Eigen::Vector3d>& x, double total, TriadStart* out) {
  if (x.size() < 4) return false;
  Eigen::MatrixXd A(x.size(), 4);
  Eigen::VectorXd b(x.size());
  for (size_t i = 0; i < x.size(); ++i) {
    A.row(i) << 2 * x[i][0], 2 * x[i][1], 2 * x[i][2], 1.0;
    b[i] = x[i].squaredNorm();
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeThinU | Eigen::ComputeThinV);
  if (!(svd.singularValues()[3] > 1e-9 * svd.singularValues()[0])) return false;
  const Eigen::Vector4d sol = svd.solve(b);
  const double r2 = sol[3] + sol.head<3>().squaredNorm();
  if (!(r2 > 0)) return false;
  out->c = sol.head<3>();
  out->M = Eigen::Matrix3d::Identity() * (total / std::sqrt(r2));
  return true;
}

// Damped Gauss-Newton on the target problem: the models are linear or
// nearly so in their coefficients, so a few steps reach the optimum.
void SolveTargets(const LeastSquaresProblem& problem, std::vector<double>* x) {
  const size_t P = x->size();
  double lambda = 1e-9;
  for (int it = 0; it < 30; ++it) {
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(P, P);
    Eigen::VectorXd g = Eigen::VectorXd::Zero(P);
    double cost = 0;
    for (const auto& ne : problem.NormalEquationsByGroup(x->data())) {
      A += ne.jtj;
      g += ne.jtr;
      cost += ne.rss;
    }
    bool stepped = false;
    for (int tries = 0; tries < 10 && !stepped; ++tries, lambda *= 100) {
      Eigen::MatrixXd Ad = A;
      for (size_t i = 0; i < P; ++i) Ad(i, i) += lambda * (A(i, i) > 0 ? A(i, i) : 1.0);
      const Eigen::VectorXd dx = -Ad.ldlt().solve(g);
      if (!dx.allFinite()) continue;
      std::vector<double> trial = *x;
      for (size_t i = 0; i < P; ++i) trial[i] += dx[i];
      std::vector<double> res(problem.num_residuals());
      problem.Residuals(trial.data(), res.data());
      double c = 0;
      for (double v : res) c += v * v;
      if (std::isfinite(c) && c <= cost) {
        stepped = true;
        *x = trial;
        lambda = std::max(1e-12, lambda / 1000);
        if (cost - c <= 1e-14 * cost) return;
      }
    }
    if (!stepped) return;
  }
}

}  // namespace

std::vector<double> InvariantStart(const FitSetup& setup, const FitResult& r, std::string* how) {
  const Dataset& d = *setup.data;
  const ReferenceField& ref = setup.config->reference;
  std::vector<double> targets[2];
  std::string kinds;
  for (int t : {INCAL_TRIAD_GRAVITY, INCAL_TRIAD_MAGNETIC}) {
    if (!setup.model->UsesTriad(t)) continue;
    const std::vector<double>& raw = t == INCAL_TRIAD_GRAVITY ? d.raw_g : d.raw_b;
    const double total = t == INCAL_TRIAD_GRAVITY ? ref.gravity : ref.field_nT;
    std::vector<Eigen::Vector3d> x;
    for (size_t s : setup.fit_stations) x.emplace_back(raw[3 * s], raw[3 * s + 1], raw[3 * s + 2]);
    TriadStart start;
    std::string kind = "ellipsoid";
    if (!FitEllipsoid(x, total, &start)) {
      kind = "sphere";
      if (!FitSphere(x, total, &start)) {
        *how = "uniform scale";
        return r.prepared.initial;
      }
    }
    kinds += (kinds.empty() ? "" : ", ") + std::string(t == INCAL_TRIAD_GRAVITY ? "gravity " : "magnetic ") + kind;
    targets[t].assign(3 * d.size(), 0.0);
    for (size_t s : setup.fit_stations) {
      const Eigen::Vector3d v = start.M * (Eigen::Vector3d(raw[3 * s], raw[3 * s + 1], raw[3 * s + 2]) - start.c);
      for (int k = 0; k < 3; ++k) targets[t][3 * s + k] = v[k];
    }
  }
  auto objective = MakeTargetObjective(std::move(targets[0]), std::move(targets[1]), ref.gravity, ref.field_nT);
  // The reference field's own coefficients (objective.estimate) stay as configured.
  ParameterMap map = setup.map;
  for (size_t i = setup.table.model_size; i < map.base.size(); ++i) map.Fix(i);
  auto problem = setup.Problem(*objective, map);
  std::vector<double> x = map.ToFree(r.prepared.initial);
  SolveTargets(*problem, &x);
  *how = kinds;
  return map.ToFull(x.data());
}

}  // namespace incal
