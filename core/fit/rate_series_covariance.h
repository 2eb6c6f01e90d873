// The rate coefficients' covariance after the time-series fit
// (docs/gyroscopes.md, "Sigmas"): the noise's, and with the initial
// period's bias what that mean's own error moves them by.
#ifndef INCAL_FIT_RATE_SERIES_COVARIANCE_H_
#define INCAL_FIT_RATE_SERIES_COVARIANCE_H_

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "plugin_host/model.h"
#include "problem/least_squares_problem.h"

namespace incal {

using MotionJacobian = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct RateCovariance {
  bool full_rank = false;
  std::string weakest;        // not full rank: the coefficient that dominates the weakest direction
  std::vector<double> sigma;  // per model coefficient: the rate triad's (B_W as reported), else 0
};

// J: the motions' Jacobian over `map`'s free coefficients at the solution;
// noise: per residual component. full: the model's coefficients there,
// with B_W as fitted (before the offset b0 is applied). With b0_variance
// (the initial period's bias), `jacobian_with_bias` gives J with every
// rate coefficient free, for the bias columns' dr/dB.
RateCovariance RateSeriesCovariance(const Model& model, const ParameterMap& map, const MotionJacobian& J, double noise,
                                    const std::vector<double>& full, const Eigen::Vector3d& b0,
                                    const Eigen::Vector3d* b0_variance,
                                    const std::function<MotionJacobian(const ParameterMap&)>& jacobian_with_bias);

// The scale coefficient of the rate triad's axis a.
size_t RateScaleColumn(const Model& model, int axis);

}  // namespace incal

#endif  // INCAL_FIT_RATE_SERIES_COVARIANCE_H_
