// Strategy `stepwise`: the traditional method the founding paper compares
// against (docs/models.md, "Fitting strategies").
#ifndef INCAL_STEPWISE_H_
#define INCAL_STEPWISE_H_

#include <string>
#include <vector>

#include "fit/fit_parameters.h"
#include "fit/fit_stages.h"

namespace incal {

// The steps, as lists of coefficient indices: each sensor's line (scale,
// bias and higher-order terms of one axis), then the accelerometer's
// non-orthogonality, the magnetometer's, and the misalignment; temperature
// terms go with their coefficient. ConfigError naming `config_path` for a
// model that cannot be split so (no per-axis scale, or an uncovered
// coefficient).
std::vector<std::vector<size_t>> StepwiseSteps(const Model& model, const CoefficientTable& table,
                                               const std::string& config_path);

// Runs the steps in order from *x (free coefficients of setup.map): each
// minimises the same residuals over its own coefficients, the others held at
// their current values. Stops at the first step that does not converge. The
// summary's final cost is that of `problem` (all coefficients) at the end.
incal_solve_summary SolveStepwise(const FitSetup& setup, const LeastSquaresProblem& problem, const SolveFunction& solve,
                                  FitResult* r, std::vector<double>* x);

}  // namespace incal

#endif  // INCAL_STEPWISE_H_
