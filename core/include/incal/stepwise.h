// Strategy `stepwise`: the traditional method the founding paper compares
// against (models.md, "Fitting strategies").
#ifndef INCAL_STEPWISE_H_
#define INCAL_STEPWISE_H_

#include <string>
#include <vector>

#include "incal/fit_parameters.h"

namespace incal {

// The steps, as lists of coefficient indices: each sensor's line (scale,
// bias and higher-order terms of one axis), then the accelerometer's
// non-orthogonality, the magnetometer's, and the misalignment; temperature
// terms go with their coefficient. ConfigError naming `config_path` for a
// model that cannot be split so (no per-axis scale, or an uncovered
// coefficient).
std::vector<std::vector<size_t>> StepwiseSteps(const Model& model, const CoefficientTable& table,
                                               const std::string& config_path);

}  // namespace incal

#endif  // INCAL_STEPWISE_H_
