// Parameter uncertainty of a fit with a robust loss (docs/decisions.md,
// "Robust sigmas"). The plain formula C = (J^T J / s^2)^-1 with
// s^2 = RSS / (n - h) is wrong for an M-estimator: the down-weighted
// outliers inflate s^2, and the loss's weights are missing from the
// information. This is Huber's covariance of an M-estimator, per residual
// group k and for the station blocks f_i the loss acts on (s = |f|^2, m
// rows a block):
//
//   C = A^-1 B A^-1,  A = sum_k a_k J_k^T J_k,  B = sum_k b_k J_k^T J_k
//   a_k = mean_i [rho'(s_i) + 2 s_i rho''(s_i) / m]    (expected curvature)
//   b_k = sum_i rho'(s_i)^2 s_i / (n_k - h_k)           (gradient variance per row)
//
// with J_k the group's unweighted Jacobian, n_k its rows and
// h_k = trace(A^-1 a_k J_k^T J_k) its share of the fitted degrees of
// freedom. It assumes what the loss assumes: the inliers' noise is
// homoscedastic; the outliers only lower a_k and b_k. Without a loss
// (rho(s) = s) a_k = 1 and b_k = RSS_k / (n_k - h_k): for one group, the
// plain formula exactly.
#ifndef INCAL_ROBUST_COVARIANCE_H_
#define INCAL_ROBUST_COVARIANCE_H_

#include <vector>

#include "problem/covariance.h"
#include "problem/least_squares_problem.h"
#include "problem/objective_spec.h"

namespace incal {

// rho and its first two derivatives at s = |f|^2 for scale a (a2 = a^2),
// Ceres' conventions (objective.h): huber rho = s (s <= a^2), 2 a sqrt(s) - a^2;
// cauchy rho = a^2 log(1 + s / a^2). kNone: rho = s.
struct LossValue {
  double rho = 0, d1 = 1, d2 = 0;
};
LossValue EvaluateLoss(LossKind kind, double s, double a2);

// `plain`: the problem without the loss (its residual blocks are the f_i),
// at the robust solution x; scale_per_group: the loss scale a of each
// residual group, in that group's residual units. group_sigma is each
// group's effective noise sqrt(b_k) / a_k: the noise level at which the
// plain formula would give these sigmas.
Uncertainty EstimateRobustUncertainty(const LeastSquaresProblem& plain, const double* x, LossKind kind,
                                      const std::vector<double>& scale_per_group, size_t max_correlations = 10);

}  // namespace incal

#endif  // INCAL_ROBUST_COVARIANCE_H_
