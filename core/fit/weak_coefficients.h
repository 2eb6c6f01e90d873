// Coefficients the data do not determine usefully, judged by what each
// sigma means physically rather than by the Jacobian's singular values
// alone: a well-conditioned problem can still leave a scale with a sigma
// larger than itself (four stations at one inclination) or a polynomial
// term free to swing the angles by degrees outside the positions it saw.
#ifndef INCAL_WEAK_COEFFICIENTS_H_
#define INCAL_WEAK_COEFFICIENTS_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "fit/fit_config.h"
#include "fit/fit_parameters.h"
#include "problem/least_squares_problem.h"

namespace incal {

struct WeakCoefficient {
  size_t index = 0;     // into the full coefficient vector
  double excess = 0;    // sigma measure / its limit (> 1)
  std::string reason;   // e.g. "sigma 8.1 times its nominal scale (limit 0.01)"
};

// Per free coefficient (sigma over free coefficients, in map order):
//   scale, matrix:  sigma / |nominal scale of the triad|  > limits.scale
//   bias:           sigma / reference total of its triad  > limits.bias
//   nonlinear:      sigma / reference total                > limits.nonlinear
//   angle:          sigma in degrees                       > limits.angle_deg
// Temperature terms count as sigma * span^k, span = max |T - T0| over the
// fit stations. nominal is the full "before" coefficient vector. Largest
// excess first.
std::vector<WeakCoefficient> FindWeakCoefficients(const CoefficientTable& table, const ParameterMap& map,
                                                  const Eigen::VectorXd& sigma, const std::vector<double>& nominal,
                                                  size_t base_parameters, const ReferenceField& ref,
                                                  const WeakLimits& limits, double temperature_span);

// Per free coefficient, the sigma at which FindWeakCoefficients would call
// it weak (infinity for one no limit applies to): what `incal design`
// targets.
std::vector<double> WeakSigmaLimits(const CoefficientTable& table, const ParameterMap& map,
                                    const std::vector<double>& nominal, size_t base_parameters,
                                    const ReferenceField& ref, const WeakLimits& limits, double temperature_span);

}  // namespace incal

#endif  // INCAL_WEAK_COEFFICIENTS_H_
