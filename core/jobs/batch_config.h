// A batch config (docs/batch.md, "Config"): the base fit config, the
// datasets (a glob, a list or a manifest whose columns override config keys
// per dataset) and where the outputs go; and which shard this process takes.
#ifndef INCAL_JOBS_BATCH_CONFIG_H_
#define INCAL_JOBS_BATCH_CONFIG_H_

#include <string>
#include <vector>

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

}  // namespace incal

#endif  // INCAL_JOBS_BATCH_CONFIG_H_
