// Fleet batch fits (`incal batch`, docs/batch.md): one base fit config over
// many datasets, in one process with one plugin registry and a pool of
// threads. Each dataset's outputs are those of `incal fit` (one folder per
// dataset, written atomically); a per-dataset row file records its summary
// so that an interrupted run resumes and shards merge.
//
//   incal::BatchConfig config = incal::LoadBatchConfig("configs/batch.yaml");
//   incal::BatchRun run = incal::RunBatch(config, plugins, options);
//   incal::WriteBatchSummary(run.rows, config.output_dir, shard);
#ifndef INCAL_BATCH_H_
#define INCAL_BATCH_H_

#include <atomic>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "fit/fit_config.h"
#include "plugin_host/plugin_registry.h"

namespace incal {

struct BatchDataset {
  std::string path;   // resolved
  std::string name;   // its output folder under output.dir (the file name without .csv)
  std::vector<std::string> overrides;  // from manifest columns, as --set
  std::string serial;  // from the manifest, else empty
};

struct BatchConfig {
  std::string path;
  std::string base_path;
  std::vector<BatchDataset> datasets;  // sorted by path: the order of summaries and shards
  std::string output_dir;
  double outlier_threshold = 3.5;  // robust z-score (Iglewicz and Hoaglin)
};

BatchConfig LoadBatchConfig(const std::string& path, const std::vector<std::string>& overrides = {});

struct Shard {
  long index = 0, count = 1;  // this process takes datasets i with i % count == index
  bool sharded() const { return count > 1; }
};
// --shard K/N; else SLURM_ARRAY_TASK_ID with SLURM_ARRAY_TASK_COUNT; else
// JOB_COMPLETION_INDEX with `count_option` (--shard-count); else no shards.
Shard ResolveShard(const std::string& shard_option, const std::string& count_option);

// One dataset's line in the summary.
struct BatchRow {
  size_t index = 0, total = 0;  // position in the whole (unsharded) dataset list
  std::string dataset, name, serial;
  std::string status;  // converged | not_converged | failed | error
  std::string reason;  // the status message or the error
  int exit_code = 0;   // what `incal fit` would have returned
  size_t fit_stations = 0, holdout_stations = 0;
  std::optional<double> val_rms_inc, val_rms_tf, val_rms_azi, fit_rms_inc, fit_rms_tf, fit_rms_azi;
  std::optional<double> qc_gravity_max, qc_field_max, qc_dip_max;  // max |corrected - reference| after
  size_t qc_failed_stations = 0;  // stations outside the field-QC limits (docs/compare.md)
  double time_ms = 0;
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

struct BatchProgress {
  size_t done = 0, failed = 0, skipped = 0, total = 0;
  double elapsed_s = 0;
};

struct BatchOptions {
  int jobs = 1;
  Shard shard;
  bool force = false;                   // refit datasets whose outputs are complete
  bool durable = false;                 // fsync every set as `incal fit` does (default: one syncfs at the end)
  const std::atomic<bool>* stop = nullptr;  // set by a signal: start no more datasets
  std::function<void(const BatchProgress&)> progress;  // under a lock, after each dataset
};

struct BatchRun {
  std::vector<BatchRow> rows;  // this shard's datasets, in dataset order
  bool interrupted = false;    // stopped before every dataset was done
  size_t failed = 0;
  int ExitCode() const;  // 0; 1 when some dataset failed (docs/batch.md); interrupted: 130
};

BatchRun RunBatch(const BatchConfig& config, const PluginRegistry& plugins, const BatchOptions& options);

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

#endif  // INCAL_BATCH_H_
