// A batch's rows: each dataset's line in the summary, its record (what
// resume and merge read), the summaries and the fleet outliers
// (docs/batch.md, "Outputs").
#ifndef INCAL_JOBS_BATCH_SUMMARY_H_
#define INCAL_JOBS_BATCH_SUMMARY_H_

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "jobs/batch_config.h"
#include "jobs/run_status.h"

namespace incal {

// One dataset's line in the summary.
struct BatchRow {
  size_t index = 0, total = 0;  // position in the whole (unsharded) dataset list
  std::string dataset, name, serial;
  RunStatus status = RunStatus::kError;
  std::string reason;  // the status message or the error
  int exit_code = 0;   // what `incal fit` would have returned
  size_t fit_stations = 0, holdout_stations = 0;
  std::optional<double> val_rms_inc, val_rms_tf, val_rms_azi, fit_rms_inc, fit_rms_tf, fit_rms_azi;
  std::optional<double> qc_gravity_max, qc_field_max, qc_dip_max;  // max |corrected - reference| after
  size_t qc_failed_stations = 0;  // stations outside the field-QC limits (docs/compare.md)
  double time_ms = 0;
  // With a certificate: pass or fail, and what failed ("MBX ASZ", "field QC").
  std::string certificate, certificate_failed;
  std::vector<std::pair<std::string, double>> coefficients;  // name, value
  std::vector<std::pair<std::string, std::optional<double>>> sigmas;
  // What the set was made from (SHA-256, hex), recorded so that a resumed
  // run takes the set only when all of it is unchanged: the base fit config
  // alone, with the dataset's manifest settings, the dataset file, and the
  // model and solver libraries with incal's version.
  std::string base_sha256, config_sha256, data_sha256, plugins_sha256;
  bool resumed = false;      // taken from a previous run's complete outputs
  std::string refit_reason;  // why a recorded set was fitted again (not recorded)
};

// A tool whose coefficient lies far from the fleet's.
struct FleetOutlier {
  std::string coefficient, dataset, serial;
  double value = 0, median = 0, robust_z = 0;
};
// Per coefficient over the converged rows (at least 5): robust z =
// 0.6745 (x - median) / MAD; |z| > threshold is an outlier.
std::vector<FleetOutlier> FleetOutliers(const std::vector<BatchRow>& rows, double threshold);

// summary.csv, summary.json (with the outliers) in dir; with shards,
// summary.shard-K-of-N.{csv,json}. Atomic per file.
void WriteBatchSummary(const std::vector<BatchRow>& rows, const std::string& dir, const Shard& shard,
                       double outlier_threshold);
std::string BatchSummaryCsv(const std::vector<BatchRow>& rows);
std::string BatchSummaryJson(const std::vector<BatchRow>& rows, double outlier_threshold);

// `incal batch --merge DIR...`: the rows recorded in each DIR (by every
// shard that wrote there); refuses a set that misses or repeats datasets,
// or whose records were made with different base configs.
std::vector<BatchRow> MergeBatchRows(const std::vector<std::string>& dirs);

// The row file of a dataset's outputs (in output.dir/.incal-batch/rows).
std::string BatchRowYaml(const BatchRow& row, const std::string& manifest_sha);
BatchRow BatchRowFromYaml(const std::string& text, const std::string& path, std::string* manifest_sha);

}  // namespace incal

#endif  // INCAL_JOBS_BATCH_SUMMARY_H_
