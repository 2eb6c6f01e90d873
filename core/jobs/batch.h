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
#include "jobs/batch_config.h"
#include "jobs/batch_summary.h"
#include "plugin_host/plugin_registry.h"

namespace incal {

struct BatchProgress {
  size_t done = 0, failed = 0, skipped = 0, total = 0;
  double elapsed_s = 0;
};

struct BatchOptions {
  int jobs = 1;
  Shard shard;
  bool force = false;                   // refit datasets whose outputs are complete
  bool durable = false;                 // fsync every set as `incal fit` does (default: one syncfs at the end)
  std::string record_db;                // --record: the history database (else each config's history.db)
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

}  // namespace incal

#endif  // INCAL_BATCH_H_
