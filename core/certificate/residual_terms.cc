#include "certificate/residual_terms.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "base/errors.h"

namespace incal {
namespace {

// Column j: how term j (magnitude 1) moves the 3 n reference components.
Eigen::MatrixXd Design(const ValidationVectors& v, const std::vector<const SensorTerm*>& terms, double conv) {
  const size_t n = v.g_ref.size();
  Eigen::MatrixXd a(3 * n, terms.size());
  for (size_t j = 0; j < terms.size(); ++j)
    for (size_t s = 0; s < n; ++s) {
      Eigen::Vector3d g = v.g_ref[s], b = v.b_ref[s];
      PerturbReading(*terms[j], 1.0, conv, &g, &b);
      a.block<3, 1>(3 * s, j) = terms[j]->triad == Triad::kGravity ? g - v.g_ref[s] : b - v.b_ref[s];
    }
  return a;
}

// Terms with a share above 0.1 in a direction the columns (scaled to unit
// length) leave undetermined.
std::vector<size_t> Inseparable(const Eigen::MatrixXd& scaled) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(scaled.transpose() * scaled);
  const Eigen::VectorXd& l = eig.eigenvalues();  // ascending
  std::vector<size_t> out;
  for (Eigen::Index k = 0; k < l.size(); ++k) {
    if (l[k] > 1e-10 * l[l.size() - 1]) break;
    for (Eigen::Index j = 0; j < l.size(); ++j)
      if (std::fabs(eig.eigenvectors()(j, k)) > 0.1) out.push_back(static_cast<size_t>(j));
  }
  return out;
}

void EstimateTriad(const ValidationVectors& v, Triad triad, double conv, ResidualTerms* out) {
  std::vector<const SensorTerm*> terms;
  for (const SensorTerm& t : AllSensorTerms())
    if (t.triad == triad) terms.push_back(&t);
  const size_t n = v.g_ref.size(), rows = 3 * n;
  Eigen::VectorXd y(rows);
  for (size_t s = 0; s < n; ++s)
    y.segment<3>(3 * s) = triad == Triad::kGravity ? v.g[s] - v.g_ref[s] : v.b[s] - v.b_ref[s];
  std::vector<const SensorTerm*> kept = terms;
  Eigen::MatrixXd a, scaled;
  Eigen::VectorXd norm;
  for (;;) {  // drop what the stations cannot separate, then estimate the rest
    a = Design(v, kept, conv);
    norm = a.colwise().norm().transpose();
    for (Eigen::Index j = 0; j < norm.size(); ++j)
      if (!(norm[j] > 0)) norm[j] = 1;  // a column of zeros is inseparable below
    scaled = a * norm.cwiseInverse().asDiagonal();
    const std::vector<size_t> drop = Inseparable(scaled);
    if (drop.empty()) break;
    std::vector<const SensorTerm*> next;
    for (size_t j = 0; j < kept.size(); ++j)
      if (std::find(drop.begin(), drop.end(), j) == drop.end()) next.push_back(kept[j]);
    kept = next;
  }
  const size_t p = kept.size();
  const std::string name = ToString(triad);
  if (rows <= p)
    throw DataError("certificate: " + std::to_string(n) + " validation stations give " + std::to_string(rows) +
                    " " + name + " components, not more than the " + std::to_string(p) +
                    " terms to estimate; hold out more stations (evaluation.holdout)");
  const Eigen::MatrixXd info = scaled.transpose() * scaled;
  const Eigen::MatrixXd inv = info.inverse();
  const Eigen::VectorXd xs = inv * (scaled.transpose() * y);
  const double rss = (y - scaled * xs).squaredNorm();
  const double s2 = p < rows ? rss / static_cast<double>(rows - p) : 0;
  for (const SensorTerm* t : terms) {
    TermEstimate e;
    e.term = t;
    const auto it = std::find(kept.begin(), kept.end(), t);
    if (it != kept.end()) {
      const Eigen::Index j = it - kept.begin();
      e.estimate = xs[j] / norm[j];
      e.sigma = std::sqrt(s2 * inv(j, j)) / norm[j];
    }
    out->terms.push_back(e);
  }
  out->triads.push_back({triad, rows, p, std::sqrt(rss / static_cast<double>(rows))});
}

}  // namespace

ResidualTerms EstimateResidualTerms(const ValidationVectors& v, bool gravity, bool magnetic,
                                    double gravity_unit_per_ms2) {
  ResidualTerms out;
  if (gravity) EstimateTriad(v, Triad::kGravity, gravity_unit_per_ms2, &out);
  if (magnetic) EstimateTriad(v, Triad::kMagnetic, gravity_unit_per_ms2, &out);
  return out;
}

}  // namespace incal
