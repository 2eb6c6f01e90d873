// Applying fitted coefficients to raw data (`incal apply`).
#ifndef INCAL_APPLY_H_
#define INCAL_APPLY_H_

#include <functional>
#include <memory>
#include <string>

#include "fit/fit.h"
#include "outputs/coefficients_file.h"

namespace incal {

struct ApplyResult {
  CoefficientsFile coefficients;
  std::shared_ptr<Dataset> data;
  StationResults stations;
  std::vector<std::string> warnings;  // for stderr: forced use of a failed fit, serial mismatch
};

// A coefficients.yaml checked as Apply checks it (a complete output set, not
// edited, from a converged fit, unless `force`, which warns), its model
// plugin loaded with its options, triads and constants, and its
// coefficients in the model's order (with temperature blocks: `names`).
struct AppliedModel {
  CoefficientsFile coefficients;
  std::unique_ptr<Model> model;
  std::vector<double> params;
  std::vector<std::string> names;
  std::vector<std::string> warnings;
};
AppliedModel LoadAppliedModel(const std::string& coefficients_path, const PluginRegistry& plugins, bool force);

// Reads a coefficients.yaml and a dataset (in the layout the fit used) and
// computes corrected vectors and angles per row, with angle errors where the
// data has stand angles. Coefficients from a fit whose status is not
// `converged` are refused (ConfigError, exit 2) unless `force`, and then
// carry a warning. A `# serial:` line in the data that differs from the
// coefficients' tool serial gives a warning.
ApplyResult Apply(const std::string& coefficients_path, const std::string& data_path, const PluginRegistry& plugins,
                  bool force = false);

// The same streamed: the data is read, corrected and handed to `sink` as
// stations.csv text (the header first) a block of `block_rows` rows at a
// time, so memory stays constant whatever the file's size. Blocks are
// corrected and formatted on `threads` threads (read in turn, delivered in
// order: the text does not depend on it).
struct ApplySummary {
  size_t rows = 0;
  bool has_angles = false, has_magnetic = false;
  AngleErrorStats errors;  // over all rows, where the data has stand angles
  std::vector<std::string> warnings;
};
ApplySummary ApplyStreaming(const std::string& coefficients_path, const std::string& data_path,
                            const PluginRegistry& plugins, bool force,
                            const std::function<void(const std::string&)>& sink, size_t block_rows = 4096,
                            int threads = 2);

}  // namespace incal

#endif  // INCAL_APPLY_H_
