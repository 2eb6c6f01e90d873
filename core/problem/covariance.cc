#include "problem/covariance.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace incal {

Identifiability AnalyseIdentifiability(const Eigen::MatrixXd& jtj, const std::vector<std::string>& names,
                                       double weak_ratio) {
  Identifiability id;
  const Eigen::Index P = jtj.rows();
  if (P == 0) return id;
  Eigen::VectorXd d(P);
  for (Eigen::Index i = 0; i < P; ++i) d[i] = jtj(i, i) > 0 ? 1.0 / std::sqrt(jtj(i, i)) : 0.0;
  const Eigen::MatrixXd scaled = d.asDiagonal() * jtj * d.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(scaled);
  const Eigen::VectorXd ev = es.eigenvalues().cwiseMax(0.0);  // ascending
  const double smax = std::sqrt(ev[P - 1]);
  id.condition = ev[0] > 0 ? smax / std::sqrt(ev[0]) : INFINITY;
  std::vector<bool> flagged(P, false);
  for (Eigen::Index i = 0; i < P; ++i) {
    const bool zero_column = jtj(i, i) <= 0;
    if (zero_column && !flagged[i]) {
      flagged[i] = true;
      id.directions.push_back(names[i] + " (no effect on any residual)");
    }
  }
  for (Eigen::Index k = 0; k < P; ++k) {
    const double s = std::sqrt(ev[k]);
    if (s > weak_ratio * smax) {
      ++id.rank;
      continue;
    }
    const Eigen::VectorXd v = es.eigenvectors().col(k);
    id.weak_vectors.emplace_back(v.data(), v.data() + v.size());
    std::vector<Eigen::Index> order(P);
    for (Eigen::Index i = 0; i < P; ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) { return std::fabs(v[a]) > std::fabs(v[b]); });
    std::string text;
    char buf[64];
    std::snprintf(buf, sizeof buf, "singular value ratio %.2g: ", smax > 0 ? s / smax : 0.0);
    text = buf;
    int listed = 0;
    for (Eigen::Index i : order) {
      if (std::fabs(v[i]) < 0.2 || listed == 6) break;
      std::snprintf(buf, sizeof buf, "%s%+.2f %s", listed ? " " : "", v[i], names[i].c_str());
      text += buf;
      ++listed;
      if (!flagged[i]) {
        flagged[i] = true;
      }
    }
    id.directions.push_back(text);
  }
  for (Eigen::Index i = 0; i < P; ++i)
    if (flagged[i]) id.weak.push_back(static_cast<size_t>(i));
  return id;
}

bool InvertPositiveDefinite(const Eigen::MatrixXd& m, Eigen::MatrixXd* inverse) {
  const Eigen::Index P = m.rows();
  Eigen::VectorXd d(P);
  for (Eigen::Index i = 0; i < P; ++i) {
    if (!(m(i, i) > 0)) return false;
    d[i] = 1.0 / std::sqrt(m(i, i));
  }
  Eigen::LDLT<Eigen::MatrixXd> ldlt(d.asDiagonal() * m * d.asDiagonal());
  if (ldlt.info() != Eigen::Success || !(ldlt.rcond() > 1e-14)) return false;
  *inverse = d.asDiagonal() * ldlt.solve(Eigen::MatrixXd::Identity(P, P)) * d.asDiagonal();
  return true;
}

std::vector<Correlation> StrongestCorrelations(const Eigen::MatrixXd& c, const Eigen::VectorXd& sigma, size_t max) {
  std::vector<Correlation> out;
  const Eigen::Index P = c.rows();
  for (Eigen::Index i = 0; i < P; ++i)
    for (Eigen::Index j = i + 1; j < P; ++j) {
      const double den = sigma[i] * sigma[j];
      if (den > 0) out.push_back({static_cast<size_t>(i), static_cast<size_t>(j), c(i, j) / den});
    }
  std::sort(out.begin(), out.end(),
            [](const Correlation& a, const Correlation& b) { return std::fabs(a.value) > std::fabs(b.value); });
  if (out.size() > max) out.resize(max);
  return out;
}

Uncertainty EstimateUncertainty(const std::vector<GroupNormalEquations>& groups, size_t max_correlations) {
  Uncertainty u;
  if (groups.empty()) return u;
  const Eigen::Index P = groups[0].jtj.rows();
  const size_t K = groups.size();
  std::vector<double> s2(K), h(K, 0.0);
  for (size_t k = 0; k < K; ++k) s2[k] = groups[k].rows ? groups[k].rss / groups[k].rows : 1.0;
  Eigen::MatrixXd C;
  for (int sweep = 0; sweep < 20; ++sweep) {
    Eigen::MatrixXd info = Eigen::MatrixXd::Zero(P, P);
    for (size_t k = 0; k < K; ++k)
      if (s2[k] > 0) info += groups[k].jtj / s2[k];
    if (!InvertPositiveDefinite(info, &C)) return u;
    double change = 0;
    for (size_t k = 0; k < K; ++k) {
      if (s2[k] <= 0) continue;
      h[k] = (C * groups[k].jtj).trace() / s2[k];
      const double dof = std::max(1.0, static_cast<double>(groups[k].rows) - h[k]);
      const double next = groups[k].rss / dof;
      change = std::max(change, std::fabs(next - s2[k]) / std::max(next, 1e-300));
      s2[k] = next;
    }
    if (change < 1e-12) break;
  }
  u.valid = true;
  u.covariance = C;
  u.sigma = C.diagonal().cwiseMax(0.0).cwiseSqrt();
  for (size_t k = 0; k < K; ++k) {
    u.group_sigma.push_back(std::sqrt(s2[k]));
    u.group_dof.push_back(static_cast<double>(groups[k].rows) - h[k]);
  }
  u.strongest = StrongestCorrelations(C, u.sigma, max_correlations);
  return u;
}

}  // namespace incal
