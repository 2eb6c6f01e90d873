#include "problem/robust_covariance.h"

#include <algorithm>
#include <cmath>

namespace incal {

LossValue EvaluateLoss(LossKind kind, double s, double a2) {
  LossValue v;
  v.rho = s;
  if (kind == LossKind::kHuber && s > a2) {
    const double a = std::sqrt(a2), rs = std::sqrt(s);
    v.rho = 2 * a * rs - a2;
    v.d1 = a / rs;
    v.d2 = -0.5 * a / (s * rs);
  } else if (kind == LossKind::kCauchy) {
    const double u = s / a2;
    v.rho = a2 * std::log1p(u);
    v.d1 = 1.0 / (1.0 + u);
    v.d2 = -v.d1 * v.d1 / a2;
  }
  return v;
}

namespace {

// Per group: sum of rho' + 2 s rho'' / m, of rho', of rho'^2 s, and the blocks.
struct LossSums {
  double curvature = 0, weight = 0, gradient = 0;
  size_t blocks = 0;
};

std::vector<LossSums> SumOverBlocks(const LeastSquaresProblem& plain, const double* x, LossKind kind,
                                    const std::vector<double>& scales) {
  const std::vector<ResidualGroup>& groups = plain.objective().groups();
  std::vector<double> r(plain.num_residuals());
  plain.Residuals(x, r.data());
  std::vector<LossSums> sums(groups.size());
  for (size_t k = 0; k < groups.size(); ++k) {
    const size_t m = static_cast<size_t>(groups[k].rows_per_station);
    const double a2 = scales[k] * scales[k];
    LossSums& g = sums[k];
    for (size_t row = plain.GroupOffset(k); row < plain.GroupOffset(k + 1); row += m) {
      double s = 0;
      for (size_t i = 0; i < m; ++i) s += r[row + i] * r[row + i];
      const LossValue l = EvaluateLoss(kind, s, a2);
      g.curvature += l.d1 + 2 * s * l.d2 / static_cast<double>(m);
      g.weight += l.d1;
      g.gradient += l.d1 * l.d1 * s;
      ++g.blocks;
    }
  }
  return sums;
}

}  // namespace

Uncertainty EstimateRobustUncertainty(const LeastSquaresProblem& plain, const double* x, LossKind kind,
                                      const std::vector<double>& scale_per_group, size_t max_correlations) {
  Uncertainty u;
  const std::vector<GroupNormalEquations> ne = plain.NormalEquationsByGroup(x);
  const std::vector<LossSums> sums = SumOverBlocks(plain, x, kind, scale_per_group);
  if (ne.empty() || ne[0].jtj.rows() == 0) return u;
  const Eigen::Index P = ne[0].jtj.rows();
  std::vector<double> a(ne.size());
  Eigen::MatrixXd info = Eigen::MatrixXd::Zero(P, P);
  for (size_t k = 0; k < ne.size(); ++k) {
    const LossSums& g = sums[k];
    const double blocks = std::max<double>(1.0, static_cast<double>(g.blocks));
    // The expected curvature; where the outliers' negative curvature
    // outweighs the inliers' (a 1-row group more than half outliers),
    // the weights alone.
    a[k] = g.curvature > 0 ? g.curvature / blocks : g.weight / blocks;
    info += a[k] * ne[k].jtj;
  }
  Eigen::MatrixXd info_inv;
  if (!InvertPositiveDefinite(info, &info_inv)) return u;
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(P, P);
  for (size_t k = 0; k < ne.size(); ++k) {
    const double h = a[k] * (info_inv * ne[k].jtj).trace();
    const double n = static_cast<double>(ne[k].rows);
    const double bk = sums[k].gradient / std::max(1.0, n - h);
    b += bk * ne[k].jtj;
    u.group_sigma.push_back(a[k] > 0 ? std::sqrt(bk) / a[k] : 0.0);
    u.group_dof.push_back(n - h);
  }
  u.covariance = info_inv * b * info_inv;
  u.covariance = (0.5 * (u.covariance + u.covariance.transpose())).eval();
  u.sigma = u.covariance.diagonal().cwiseMax(0.0).cwiseSqrt();
  u.strongest = StrongestCorrelations(u.covariance, u.sigma, max_correlations);
  u.valid = true;
  return u;
}

}  // namespace incal
