// Applying fitted coefficients to raw data (`incal apply`).
#ifndef INCAL_APPLY_H_
#define INCAL_APPLY_H_

#include <memory>
#include <string>

#include "incal/coefficients_file.h"
#include "incal/fit.h"

namespace incal {

struct ApplyResult {
  CoefficientsFile coefficients;
  std::shared_ptr<Dataset> data;
  StationResults stations;
};

// Reads a coefficients.yaml and a dataset (in the layout the fit used) and
// computes corrected vectors and angles per row, with angle errors where the
// data has stand angles.
ApplyResult Apply(const std::string& coefficients_path, const std::string& data_path, const PluginRegistry& plugins);

}  // namespace incal

#endif  // INCAL_APPLY_H_
