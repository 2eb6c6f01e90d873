// Comparing correction models on the same data (`incal compare`,
// docs/compare.md): variants of one base fit config, each fitted per dataset
// and per validation fold by the same Fit() as `incal fit`.
//
//   incal::CompareConfig config = incal::LoadCompareConfig("configs/compare.yaml");
//   incal::Comparison c = incal::RunComparison(config, plugins, {2, nullptr});
//   incal::WriteComparisonOutputs(c, config.output_dir);
#ifndef INCAL_COMPARE_H_
#define INCAL_COMPARE_H_

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "base/errors.h"
#include "fit/fit.h"
#include "fit/fit_config.h"
#include "jobs/compare_config.h"
#include "jobs/coverage.h"
#include "jobs/run_status.h"
#include "jobs/significance.h"
#include "fit/validation.h"

namespace incal {

// One row of comparison.csv: a fit of one fold, or a variant's summary over
// its folds (fold "all").
struct ComparisonRow {
  std::string variant, dataset, fold;
  RunStatus status = RunStatus::kError;
  std::string message;  // the fit's status message or the error
  std::optional<double> coefficients, iterations, time_ms, cost, aic, bic;
  size_t n_fit = 0, n_val = 0;
  std::optional<double> res_rms_g, res_rms_b;  // per component, physical units
  AngleErrorStats fit, val;
  bool has_val = false;
  std::optional<double> qc_pass_rate;  // over validation stations (fit stations without validation)
  std::vector<std::string> weak;
  std::vector<CoverageWarning> warnings;
  bool summary = false;
  // A numeric column of comparison.csv; empty where the row has none.
  std::optional<double> Column(RankColumn column) const;
};

// Everything about one variant on one dataset.
struct VariantOutcome {
  size_t variant = 0, dataset = 0;
  std::vector<ComparisonRow> folds;
  ComparisonRow summary;
  // The fit whose coefficients represent the variant (all stations, or the
  // holdout fit), when there is one; and the pooled validation errors per
  // station (each station's error from the fold that held it out).
  std::shared_ptr<FitResult> representative;
  std::vector<std::optional<StationErrors>> validation_errors;
  bool ranked = false;  // converged in every fit, so it enters the ranking
  std::string not_ranked_reason;
  std::optional<VariantSignificance> significance;  // ranked variants, when assessed
};

struct Comparison {
  const CompareConfig* config = nullptr;  // RunComparison's; the caller keeps it alive while it reads this
  std::vector<std::shared_ptr<const Dataset>> datasets;
  std::vector<std::vector<Fold>> folds;  // per dataset
  std::vector<VariantOutcome> outcomes;  // dataset-major, in variant order
  // Per dataset: outcome indices, best first by config.rank_by, then the
  // unranked ones.
  std::vector<std::vector<size_t>> ranking;
  std::vector<DatasetSignificance> significance;  // per dataset: the best, the recommended and why
  double time_ms = 0;
  double significance_ms = 0;  // of time_ms, the bootstrap's
  // kExitSuccess when every variant was ranked, else kExitNotConverged.
  incal::ExitCode ExitCode() const;
};

struct CompareProgress {
  size_t done = 0, total = 0, failed = 0;
  std::string last;  // "variant / dataset / fold: status"
};

struct CompareOptions {
  int jobs = 1;
  std::function<void(const CompareProgress&)> progress;  // called under a lock after each fit
};

Comparison RunComparison(const CompareConfig& config, const PluginRegistry& plugins, const CompareOptions& options);

}  // namespace incal

#endif  // INCAL_COMPARE_H_
