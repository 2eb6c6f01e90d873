// Parameter uncertainty and identifiability after a fit (docs/models.md, "What
// every fit reports").
//
// Covariance: C = (sum_k J_k^T J_k / s_k^2)^-1 with s_k^2 the noise variance
// of residual group k estimated from its own residuals, s_k^2 = RSS_k /
// (n_k - h_k), where h_k = trace(C J_k^T J_k / s_k^2) is the group's share of
// the fitted degrees of freedom (sum_k h_k = number of free coefficients).
// The two are solved together by a few fixed-point sweeps.
//
// Identifiability: singular values of the column-scaled Jacobian, from the
// eigenvalues of D J^T J D with D = diag(J^T J)^-1/2. A direction whose
// singular value is below `weak_ratio` times the largest is weak; the
// coefficients with the largest components in it are named.
#ifndef INCAL_COVARIANCE_H_
#define INCAL_COVARIANCE_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "problem/least_squares_problem.h"

namespace incal {

struct Correlation {
  size_t a = 0, b = 0;  // free-coefficient indices
  double value = 0;
};

struct Uncertainty {
  bool valid = false;                 // false when rank-deficient
  Eigen::VectorXd sigma;              // per free coefficient, in the coefficient's unit
  Eigen::MatrixXd covariance;
  std::vector<double> group_sigma;    // estimated noise per residual group, in residual units
  std::vector<double> group_dof;      // n_k - h_k
  std::vector<Correlation> strongest;  // largest |correlation| first
};

struct Identifiability {
  size_t rank = 0;
  double condition = 0;  // of the column-scaled Jacobian
  std::vector<size_t> weak;  // free-coefficient indices in weak directions
  std::vector<std::string> directions;  // human description of each weak direction
  std::vector<std::vector<double>> weak_vectors;  // each weak direction, over free coefficients
};

// weak_ratio: singular-value ratio below which a direction counts as weak.
Identifiability AnalyseIdentifiability(const Eigen::MatrixXd& jtj, const std::vector<std::string>& names,
                                       double weak_ratio = 1e-6);

Uncertainty EstimateUncertainty(const std::vector<GroupNormalEquations>& groups, size_t max_correlations = 10);

// The inverse of a symmetric positive definite matrix, by LDLT of its
// column-scaled form (D M D, D = diag(M)^-1/2); false when M is not
// numerically positive definite (reciprocal condition <= 1e-14).
bool InvertPositiveDefinite(const Eigen::MatrixXd& m, Eigen::MatrixXd* inverse);

// The `max` largest |correlations| of covariance c (sigma: its diagonal's
// square roots), largest first.
std::vector<Correlation> StrongestCorrelations(const Eigen::MatrixXd& c, const Eigen::VectorXd& sigma, size_t max);

}  // namespace incal

#endif  // INCAL_COVARIANCE_H_
