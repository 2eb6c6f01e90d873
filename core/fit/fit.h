// Fitting one dataset in-process: the library API behind `incal fit`.
//
//   incal::PluginRegistry plugins;
//   incal::FitConfig config = incal::LoadFitConfig("configs/fit.yaml");
//   incal::FitResult result = incal::Fit(config, plugins);
//   incal::WriteFitOutputs(result, config.output_dir);
//
// Fit is reentrant: several fits may run at once on different threads
// sharing one registry. Its stages are in fit_stages.h.
#ifndef INCAL_FIT_H_
#define INCAL_FIT_H_

#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "data/dataset.h"
#include "data/static_intervals.h"
#include "fit/fit_config.h"
#include "fit/fit_types.h"
#include "fit/station_results.h"
#include "fit/weak_coefficients.h"
#include "geometry/statistics.h"
#include "plugin_host/model.h"
#include "plugin_host/plugin_registry.h"
#include "plugin_host/temperature_terms.h"
#include "problem/covariance.h"
#include "problem/objective.h"

namespace incal {

struct RateSeriesResult;  // fit/rate_series_fit.h

struct CoefficientReport {
  std::string name;
  CoefficientGroup group = CoefficientGroup::kOther;
  CoefficientKind kind = CoefficientKind::kOther;
  std::string unit;
  double value = 0;
  std::optional<double> sigma;  // empty when fixed or when the fit is rank-deficient
  bool fixed = false;
  bool unused = false;     // of a triad the dataset lacks: not fitted, not written
  bool gauge = false;      // held to fix a direction the invariants cannot see
  bool weak = false;       // named by the rank check or the physical sigma check
  std::string weak_reason;
  // |value| / sigma; empty without a sigma.
  std::optional<double> ValueOverSigma() const {
    if (!sigma || !(*sigma > 0)) return std::nullopt;
    return std::fabs(value) / *sigma;
  }
};

struct CostHistoryEntry {
  int step = 0;       // accepted steps over all solver stages, 1-based
  int iteration = 0;  // the solver's own iteration number
  double cost = 0;
};

// A fit's results, grouped by the stage that fills them (fit_stages.h
// runs the stages in this order).

// PrepareFit: what is fitted, over which stations, from which "before".
struct FitPreparation {
  std::string solver;            // the solver plugin's name
  uint32_t triads = 0;           // INCAL_TRIAD_BIT set fitted (model's and the data's)
  std::vector<bool> is_holdout;  // per station
  size_t fit_stations = 0, holdout_stations = 0;
  std::vector<std::string> constant_names;
  std::vector<double> constants;
  double scale_g = 0, scale_b = 0;  // uniform "before" scales per triad
  std::vector<double> initial;      // full coefficient vector, "before"
  std::vector<ResidualGroup> residual_groups;  // the objective's, with their sigmas
  std::vector<std::string> unused;             // coefficients of a triad the data lack
  // invariant objective: the directions no invariant sees, and the
  // coefficient held for each (docs/models.md, "Gauge").
  std::vector<std::string> gauge;
  std::vector<std::string> gauge_fixed;
};

// SolveFit: every solver stage together (the robust one included).
struct FitSolve {
  // Where the solver started: "uniform scale", "linear least squares",
  // "ellipsoid" (the invariant objective's start, found in PrepareFit), ...
  std::string start;
  int iterations = 0;
  double cost_initial = 0, cost_final = 0;
  std::vector<CostHistoryEntry> cost_history;  // after each accepted step
};

// RobustStage, with a robust loss: the first (plain) stage, and the
// per-group noise levels (physical units, MAD) the loss scales were set from.
struct FitRobustStage {
  int plain_iterations = 0;
  double plain_cost = 0;
  std::vector<double> noise;
};

// AssessFit: the solution, its covariance, and what the data do not determine.
struct FitAssessment {
  std::vector<double> final_params;  // full coefficient vector, fitted
  std::vector<std::string> free_names;
  Identifiability identifiability;
  Uncertainty uncertainty;
  std::vector<WeakCoefficient> weak_by_sigma;  // largest excess first (weak_coefficients.h)
  std::vector<std::string> fixed_weak;         // held at nominal by allow_weak (Fit()'s repeats)
};

// EvaluateFit: per-station results before and after, their statistics, QC.
struct FitEvaluation {
  ReferenceField reference;                  // as configured, with objective.estimate's fitted values
  StationResults after;                      // per station, calibrated
  std::vector<StationErrors> before_errors;  // per station, uncalibrated ("before")
  AngleErrorStats before_fit, before_holdout, after_fit, after_holdout;
  FieldQc qc_before, qc_after;
  std::vector<float> normalised_g, normalised_b;  // per station (ResidualsAgainstReference); empty without the triad
  double residual_rms_gravity = 0, residual_rms_magnetic = 0;  // per component, physical units
  std::vector<FlaggedResidual> largest_residuals;              // largest first
  // Stations beyond evaluation.max_normalised_residual that a robust loss
  // down-weighted (without a loss they fail the fit), largest first.
  std::vector<FlaggedResidual> down_weighted;
};

struct FitResult {
  // The verdict: AssessFit's, or EvaluateFit's for a station far off.
  FitStatus status = FitStatus::kFailed;
  std::string status_message;
  // What was fitted.
  FitConfig config;
  std::shared_ptr<Dataset> data;
  std::shared_ptr<Model> model;
  std::shared_ptr<const StaticDetection> static_detection;  // dataset.static
  std::shared_ptr<const RateSeriesResult> rate_series;      // dataset.static with a rate triad

  FitPreparation prepared;
  FitSolve solve;
  FitRobustStage robust;
  FitAssessment assessment;
  std::vector<CoefficientReport> coefficients;  // Fit(), from the stages above
  FitEvaluation evaluation;
  double time_fit_ms = 0, time_total_ms = 0;  // Fit(): the solve, and everything

  // Exit code for this result (docs/formats.md): kExitSuccess, or
  // kExitNotConverged when not converged, failed, rank-deficient or with
  // weak coefficients.
  int ExitCode() const;
};

// What can be checked of a config without its data, as Fit() checks it:
// IsValid, the model and solver plugins and their options, model.fixed
// (known names, something left to fit) and solver.bounds. ConfigError (or
// PluginError) naming the key.
void CheckFitConfig(const FitConfig& config, const PluginRegistry& plugins);
// Reads the dataset the config names and fits it.
//
// What throws and what comes back as a status:
// - throws ConfigError (exit 2) for a config that is not valid or does not
//   suit the data (a missing reference, a hold-out station not in it);
//   PluginError (exit 4) for a plugin that cannot be found, loaded or set
//   up; DataError (exit 3) for data that cannot be read or fitted (a bad
//   CSV, implausible stand angles, fewer stations than free coefficients,
//   a model that cannot be prepared on them); Interrupted when
//   config.stop_requested() says so;
// - returns status kNotConverged when the solver stopped at its limits, and
//   kFailed when it failed, the solution is rank-deficient, a coefficient is
//   weak (model.weak_limits) or a station is an outlier; status_message
//   says which. The result's angles and outputs are then still filled in
//   as far as they go, for the report.
// Thread-safe: fits may run at once on one registry (docs/reliability.md).
FitResult Fit(const FitConfig& config, const PluginRegistry& plugins);
// Fits an already-loaded dataset (for compare, batch and tests); throws
// and returns as the one above, but for reading the data.
FitResult Fit(const FitConfig& config, const PluginRegistry& plugins, std::shared_ptr<Dataset> data);

// Which stations are held out (docs/formats.md, evaluation.holdout).
std::vector<bool> SelectHoldout(const HoldoutSpec& spec, const Dataset& data);

}  // namespace incal

#endif  // INCAL_FIT_H_
