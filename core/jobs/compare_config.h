// A compare config (docs/compare.md, "Config"): a base fit config, its
// variants (explicit and a grid), the datasets, the validation and the
// coverage limits.
#ifndef INCAL_JOBS_COMPARE_CONFIG_H_
#define INCAL_JOBS_COMPARE_CONFIG_H_

#include <optional>
#include <string>
#include <vector>

#include "fit/fit_config.h"
#include "jobs/coverage.h"
#include "jobs/rank_column.h"
#include "jobs/significance.h"
#include "fit/validation.h"

namespace incal {

struct CompareVariant {
  std::string name;
  std::string settings;  // what it sets, as text for the reports
  std::optional<FitConfig> config;  // empty when its settings do not make a valid config...
  std::string error;                // ...and then why
};

struct CompareConfig {
  std::string path;
  std::string base_path;
  FitConfig base;
  std::vector<std::string> datasets;  // resolved paths
  std::vector<CompareVariant> variants;
  ValidationSpec validation;
  CoverageLimits coverage;
  RankColumn rank_by = RankColumn::kValRmsAzi;
  SignificanceSpec significance;
  std::string output_dir;
};

CompareConfig LoadCompareConfig(const std::string& path, const std::vector<std::string>& overrides = {});

}  // namespace incal

#endif  // INCAL_JOBS_COMPARE_CONFIG_H_
