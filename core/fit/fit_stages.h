// The stages of one fit, in the order Fit() runs them, for commands that
// reuse parts of a fit (compare, batch) with the same numbers:
//
//   PrepareFit   config and data checks, holdout, model constants, the
//                "before" coefficients, fixed coefficients, the objective
//   SolveFit     joint or stepwise, from the starting point
//   RobustStage  with a robust loss: scales from the plain fit, then the
//                robust fit from the plain solution
//   AssessFit    covariance, identifiability, weak coefficients -> status
//   EvaluateFit  per-station results before and after, statistics, QC
//
// With allow_weak, Fit() repeats SolveFit..AssessFit with one more weak
// coefficient fixed each time.
//
// Each stage writes its own group of FitResult (fit.h): PrepareFit
// `prepared`, SolveFit `solve`, RobustStage `robust`, AssessFit `assessment`
// (and status), EvaluateFit `evaluation` (and status for a station far off);
// Fit() itself the coefficient table, `assessment.fixed_weak` and the times.
#ifndef INCAL_FIT_STAGES_H_
#define INCAL_FIT_STAGES_H_

#include <functional>
#include <future>
#include <memory>
#include <vector>

#include "fit/fit.h"
#include "fit/fit_parameters.h"
#include "plugin_host/solver.h"
#include "problem/least_squares_problem.h"
#include "problem/objective.h"

namespace incal {

// The config's model and solver; an unknown plugin or option is an error
// naming the key (or the --set that gave it).
std::shared_ptr<Model> MakeModel(const FitConfig& config, const PluginRegistry& plugins);
std::unique_ptr<Solver> MakeSolver(const FitConfig& config, const PluginRegistry& plugins);

// What the stages share, built by PrepareFit.
struct FitSetup {
  const FitConfig* config = nullptr;  // the caller's, alive for the whole fit
  std::shared_ptr<Dataset> data;
  std::shared_ptr<Model> model;
  std::unique_ptr<Solver> solver;
  bool uses_gravity = false, uses_magnetic = false;
  std::vector<size_t> fit_stations;
  std::unique_ptr<TemperatureTerms> temperature;
  double temperature_span = 0;  // max |T - T0| over the fit stations
  CoefficientTable table;
  ParameterMap map;  // which coefficients are free
  std::unique_ptr<Objective> objective;
  std::vector<double> start;  // full vector the solve starts from (invariant: from the ellipsoid); empty: r->initial

  std::unique_ptr<LeastSquaresProblem> Problem(const Objective& objective, const ParameterMap& map) const;
};

// Runs one solve of `problem` from *x with the config's bounds, recording
// the cost history in the result.
using SolveFunction = std::function<incal_solve_summary(const LeastSquaresProblem& problem, std::vector<double>* x)>;
SolveFunction MakeSolveFunction(const FitSetup& setup, FitResult* r);

// `model`: an instance of config.model made by the caller (e.g. to learn
// which columns to read), or null to make one here.
FitSetup PrepareFit(const FitConfig& config, const PluginRegistry& plugins, std::shared_ptr<Dataset> data,
                    FitResult* r, std::shared_ptr<Model> model = nullptr);
// From r->initial over setup.map: the free coefficients in *x.
incal_solve_summary SolveFit(const FitSetup& setup, const LeastSquaresProblem& problem, const SolveFunction& solve,
                             FitResult* r, std::vector<double>* x);
// The robust stage's problem, its objective (which the problem refers to)
// and the loss scale of each residual group, in residual units.
struct RobustFit {
  std::unique_ptr<Objective> objective;
  std::unique_ptr<LeastSquaresProblem> problem;
  std::vector<double> scales;
};
// With a robust loss configured, solves the robust problem from *x (the
// plain solution) and returns it; otherwise returns an empty RobustFit.
RobustFit RobustStage(const FitSetup& setup, const LeastSquaresProblem& plain, const SolveFunction& solve,
                      FitResult* r, std::vector<double>* x, incal_solve_summary* summary);
// `plain`: the problem without a loss; `robust`: RobustStage's result (its
// problem null without a loss). The rank check uses the problem solved
// last; the covariance is Huber's for an M-estimator with a loss
// (robust_covariance.h), the plain one otherwise.
void AssessFit(const FitSetup& setup, const LeastSquaresProblem& plain, const RobustFit& robust,
               const incal_solve_summary& summary, const std::vector<double>& x, FitResult* r);
// What is kept of the uncalibrated state (r->initial): angle errors, their
// statistics and the field QC. It does not depend on the solve, so Fit()
// computes it on a second thread while the solve runs (--jobs > 1).
struct BeforeState {
  std::vector<StationErrors> errors;
  AngleErrorStats fit, holdout;
  FieldQc qc;
};
BeforeState EvaluateBefore(const FitSetup& setup, const std::vector<double>& initial,
                           const std::vector<bool>& is_holdout, const ReferenceField& reference);
// `before`: EvaluateBefore's result when computed already (valid future),
// otherwise it is computed here.
void EvaluateFit(const FitSetup& setup, FitResult* r, std::future<BeforeState>* before = nullptr);

}  // namespace incal

#endif  // INCAL_FIT_STAGES_H_
