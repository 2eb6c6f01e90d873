#include "fit/fit_stages.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <future>
#include <numeric>
#include <random>
#include <set>
#include <unordered_map>

#include <Eigen/Cholesky>

#include "base/errors.h"
#include "base/parallel_for.h"
#include "data/plausibility.h"
#include "fit/invariant_gauge.h"
#include "fit/invariant_start.h"
#include "fit/stepwise.h"
#include "fit/weak_coefficients.h"
#include "plugin_host/coefficient_units.h"
#include "problem/invariant_objective.h"
#include "problem/reference_objective.h"
#include "problem/robust_covariance.h"
#include "problem/robust_objective.h"

namespace incal {
namespace {

constexpr int kReferenceGroup = 3;  // the objective's reference coefficients (after the plugin ABI's groups)

// reference total / median raw norm over the given stations.
double UniformScale(const std::vector<double>& raw, const std::vector<size_t>& stations, double total,
                    const std::string& what, const std::string& path) {
  std::vector<double> norms;
  norms.reserve(stations.size());
  for (size_t s : stations) norms.push_back(Eigen::Map<const Eigen::Vector3d>(&raw[3 * s]).norm());
  const double m = Median(norms);
  if (!(m > 0)) throw DataError(path + ": the raw " + what + " readings are all zero; cannot scale them");
  return total / m;
}

// For a model linear in its coefficients the reference residuals are linear
// in x, so one exact Gauss-Newton step from any x is the linear
// least-squares solution. Returns false (x unchanged) if it is singular.
bool LinearLeastSquaresStart(const LeastSquaresProblem& problem, std::vector<double>* x) {
  const size_t P = x->size();
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(P, P);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(P);
  for (const auto& g : problem.NormalEquationsByGroup(x->data())) {
    A += g.jtj;
    b += g.jtr;
  }
  Eigen::VectorXd d(P);
  for (size_t i = 0; i < P; ++i) {
    if (!(A(i, i) > 0)) return false;
    d[i] = 1.0 / std::sqrt(A(i, i));
  }
  Eigen::LDLT<Eigen::MatrixXd> ldlt(d.asDiagonal() * A * d.asDiagonal());
  if (ldlt.info() != Eigen::Success || !(ldlt.rcond() > 1e-14)) return false;
  const Eigen::VectorXd dx = -d.cwiseProduct(ldlt.solve(d.cwiseProduct(b)));
  for (size_t i = 0; i < P; ++i) (*x)[i] += dx[i];
  return true;
}


// FitConfig::start_perturbation: a poor starting point, for testing solvers.
void PerturbStart(const FitSetup& setup, std::vector<double>* x) {
  std::mt19937_64 rng(setup.config->start_seed);
  std::normal_distribution<double> n(0.0, setup.config->start_perturbation);
  const ReferenceField& ref = setup.config->reference;
  for (size_t i = 0; i < setup.map.free_index.size(); ++i) {
    const int f = setup.map.free_index[i];
    if (f < 0) continue;
    const double total = setup.table.groups[i] == INCAL_GROUP_MAGNETIC ? ref.field_nT : ref.gravity;
    switch (setup.table.kinds[i]) {
      case INCAL_KIND_SCALE:
      case INCAL_KIND_MATRIX: (*x)[f] *= 1.0 + n(rng); break;
      case INCAL_KIND_ANGLE: (*x)[f] += n(rng); break;
      default: (*x)[f] += n(rng) * total;
    }
  }
}

// The reference values the fitted triads and the objective use must be
// given; the others may be left out (a single-triad fit).
void CheckReferenceField(const ReferenceField& f, bool ug, bool ub, bool invariant, const std::string& cfg) {
  const std::string at = cfg + ": reference.";
  if (ug && !f.has_gravity) throw ConfigError(at + "gravity: missing; the data have an accelerometer (gx, gy, gz)");
  if (ub && !f.has_field) throw ConfigError(at + "field_nT: missing; the data have a magnetometer (bx, by, bz)");
  if (ub && !f.has_dip && !invariant)
    throw ConfigError(at + "dip_deg: missing; the reference objective needs it for the magnetometer's reference vector");
  if (ub && ug && !f.has_dip && invariant)
    throw ConfigError(at + "dip_deg: missing; the invariant objective's dip residual needs it with both triads");
}

// objective.estimate: what each estimated quantity needs in the data.
void CheckEstimate(const ReferenceEstimate& e, bool invariant, bool ug, bool ub, const std::string& cfg) {
  const std::string at = cfg + ": objective.estimate: ";
  if (e.gravity && !ug) throw ConfigError(at + "gravity: the data have no accelerometer (gx, gy, gz)");
  if (e.field && !ub) throw ConfigError(at + "field: the data have no magnetometer (bx, by, bz)");
  if (e.dip && !(ub && (ug || !invariant)))
    throw ConfigError(at + "dip: " + (invariant ? "the invariant dip needs both triads" : "the data have no magnetometer"));
}

// A total and its triad's scale are not separable: scaling both together
// leaves every residual's zero where it is and shrinks the rest, so the fit
// would drive both towards zero. The scale must be held at a known value.
void CheckEstimateSeparable(const Model& model, const CoefficientTable& table, const ParameterMap& map,
                            const ReferenceEstimate& e, const std::string& cfg) {
  for (int t : {INCAL_TRIAD_GRAVITY, INCAL_TRIAD_MAGNETIC}) {
    if (!(t == INCAL_TRIAD_GRAVITY ? e.gravity : e.field)) continue;
    std::string free;
    for (size_t c : model.columns(t)) {
      const int kind = table.kinds[c];
      if ((kind == INCAL_KIND_SCALE || kind == INCAL_KIND_MATRIX) && map.free_index[c] >= 0)
        free += (free.empty() ? "" : ", ") + table.names[c];
    }
    if (free.empty()) continue;
    const bool g = t == INCAL_TRIAD_GRAVITY;
    throw ConfigError(cfg + ": objective.estimate: " + (g ? "gravity" : "field") + ": the " +
                      (g ? "gravity" : "field") + " total is not separable from the " +
                      (g ? "accelerometer" : "magnetometer") + "'s scale (" + free +
                      " are free): scaling both together changes no residual's zero and shrinks the rest, so the "
                      "fit would drive both towards zero. Hold the scale at a known value (model.fixed) or do not "
                      "estimate the total; the dip can always be estimated");
  }
}

// The reference field with the estimated values (objective.estimate).
ReferenceField EstimatedReference(const CoefficientTable& table, const std::vector<double>& p, ReferenceField ref) {
  for (size_t i = table.model_size; i < table.names.size(); ++i) {
    if (table.names[i] == "G_ref") ref.gravity = p[i];
    if (table.names[i] == "B_ref") ref.field_nT = p[i];
    if (table.names[i] == "dip_ref") ref.dip_deg = p[i];
  }
  return ref;
}

// Coefficients of a triad the data lack, and the alignment between the
// triads when only one is present, are held (at nominal) and not reported.
void FixUnusedCoefficients(const Model& model, const CoefficientTable& table, ParameterMap* map, FitResult* r) {
  const size_t P = model.num_parameters();
  const std::vector<bool> used = UsedCoefficients(model);
  for (size_t i = 0; i < table.model_size; ++i) {
    if (used[i % P]) continue;
    map->Fix(i);
    r->prepared.unused.push_back(table.names[i]);
  }
  if (map->num_free == 0)
    throw ConfigError("model '" + model.name() + "': every coefficient of the triad in the data is fixed");
}

}  // namespace

std::shared_ptr<Model> MakeModel(const FitConfig& config, const PluginRegistry& plugins) {
  return std::make_shared<Model>(plugins.Find(INCAL_PLUGIN_MODEL, config.model.plugin, config.Where("model.plugin")),
                                 config.model.options, config.Where("model.options"));
}
std::unique_ptr<Solver> MakeSolver(const FitConfig& config, const PluginRegistry& plugins) {
  return std::make_unique<Solver>(plugins.Find(INCAL_PLUGIN_SOLVER, config.solver.plugin, config.Where("solver.plugin")),
                                  config.solver.options, config.Where("solver.options"));
}


std::unique_ptr<LeastSquaresProblem> FitSetup::Problem(const Objective& o, const ParameterMap& m) const {
  auto problem = std::make_unique<LeastSquaresProblem>(*data, *model, o, fit_stations, m, temperature.get());
  problem->set_threads(config->threads);
  return problem;
}

namespace {

// A dataset may hold one of the model's triads: only that one is fitted.
void RestrictToPresentTriads(const Dataset& d, Model* model) {
  const uint32_t present = (d.has_gravity ? INCAL_TRIAD_BIT(INCAL_TRIAD_GRAVITY) : 0u) |
                           (d.has_magnetic ? INCAL_TRIAD_BIT(INCAL_TRIAD_MAGNETIC) : 0u);
  if ((model->triads() & present) == 0)
    throw DataError(d.path + ": model '" + model->name() + "' corrects " +
                    (model->UsesTriad(INCAL_TRIAD_GRAVITY) && model->UsesTriad(INCAL_TRIAD_MAGNETIC)
                         ? "an accelerometer (gx, gy, gz) or a magnetometer (bx, by, bz); the data have neither"
                     : model->UsesTriad(INCAL_TRIAD_GRAVITY) ? "an accelerometer; the data have no gx, gy, gz columns"
                                                             : "a magnetometer; the data have no bx, by, bz columns"));
  model->RestrictTriads(present);
}

void SelectFitStations(const FitConfig& config, const Dataset& d, FitSetup* setup, FitResult* r) {
  r->prepared.is_holdout = SelectHoldout(config.holdout, d);
  setup->fit_stations.reserve(
      d.size() - static_cast<size_t>(std::count(r->prepared.is_holdout.begin(), r->prepared.is_holdout.end(), true)));
  for (size_t s = 0; s < d.size(); ++s)
    if (!r->prepared.is_holdout[s]) setup->fit_stations.push_back(s);
  r->prepared.fit_stations = setup->fit_stations.size();
  r->prepared.holdout_stations = d.size() - setup->fit_stations.size();
}

// The model's data-derived constants, each triad's uniform scale, and the
// nominal start (with temperature terms at zero).
void PrepareScales(const FitConfig& config, const Dataset& d, FitSetup* setup, FitResult* r) {
  Model& model = *setup->model;
  const bool ug = setup->uses_gravity, ub = setup->uses_magnetic;
  model.Prepare(ug ? d.raw_g.data() : nullptr, ub ? d.raw_b.data() : nullptr, d.size());
  r->prepared.constant_names = model.constant_names();
  r->prepared.constants = model.constants();
  {  // the two triads' scales side by side; an error is the accelerometer's first, as in sequence
    double scale[2] = {1.0, 1.0};
    std::exception_ptr failed[2];
    ParallelFor(ug && ub ? config.threads : 1, 2, [&](size_t k, int) {
      try {
        const ReferenceField& f = config.reference;
        if (k == 0 && ug) scale[0] = UniformScale(d.raw_g, setup->fit_stations, f.gravity, "accelerometer", d.path);
        if (k == 1 && ub) scale[1] = UniformScale(d.raw_b, setup->fit_stations, f.field_nT, "magnetometer", d.path);
      } catch (...) {
        failed[k] = std::current_exception();
      }
    });
    for (const std::exception_ptr& e : failed)
      if (e) std::rethrow_exception(e);
    r->prepared.scale_g = scale[0], r->prepared.scale_b = scale[1];
  }
  r->prepared.initial = model.Nominal(r->prepared.scale_g, r->prepared.scale_b);
  if (config.temperature.order > 0) {
    if (!d.has_temp)
      throw DataError(d.path + ": model.temperature needs a 'temp' column (degrees C)" +
                      std::string(config.dataset.columns.count("temp") ? "; check dataset.columns.temp" : ""));
    setup->temperature = std::make_unique<TemperatureTerms>(config.temperature, d.temp, model.num_parameters());
    r->prepared.initial.resize(setup->temperature->expanded_parameters(),
                               0.0);  // no temperature dependence to start with
    for (size_t s : setup->fit_stations)
      setup->temperature_span = std::max(setup->temperature_span, std::fabs(setup->temperature->dT(s)));
  }
}

// The coefficient table (the model's, then the objective's reference
// parameters), the objective, and which coefficients are free.
void BuildProblemTable(const FitConfig& config, const Dataset& d, StandDirectionArrays* directions, FitSetup* setup,
                       FitResult* r) {
  const Model& model = *setup->model;
  const bool invariant = config.objective.kind == ObjectiveKind::kInvariant;
  const bool ug = setup->uses_gravity, ub = setup->uses_magnetic;
  const std::string& cfg = config.config_path;
  setup->table = MakeTable(model, config.temperature.order);
  setup->table.model_size = setup->table.names.size();
  const ReferenceEstimate& estimate = config.objective.estimate;
  CheckEstimate(estimate, invariant, ug, ub, cfg);
  setup->objective = invariant ? MakeInvariantObjective(config.reference, config.objective, ug, ub, estimate)
                               : MakeReferenceObjective(d, config.reference, config.objective, ug, ub, estimate,
                                                        config.threads, directions);
  for (const ReferenceParameter& p : setup->objective->reference_parameters()) {
    setup->table.names.push_back(p.name);
    setup->table.groups.push_back(kReferenceGroup);
    setup->table.kinds.push_back(INCAL_KIND_OTHER);
    setup->table.axes.push_back(-1);
    r->prepared.initial.push_back(p.value);
  }
  setup->map = BuildParameterMap(model, setup->table, r->prepared.initial, config);
  FixUnusedCoefficients(model, setup->table, &setup->map, r);
  CheckEstimateSeparable(model, setup->table, setup->map, estimate, cfg);
  r->prepared.residual_groups = setup->objective->groups();
}

}  // namespace

FitSetup PrepareFit(const FitConfig& config, const PluginRegistry& plugins, std::shared_ptr<Dataset> data,
                    FitResult* r, std::shared_ptr<Model> model_in) {
  std::string error;
  if (!config.IsValid(&error)) throw ConfigError(error);
  FitSetup setup;
  setup.config = &config;
  setup.data = data;
  r->config = config;
  r->data = data;
  setup.model = model_in ? model_in : MakeModel(config, plugins);
  setup.solver = MakeSolver(config, plugins);
  r->model = setup.model;
  r->prepared.solver = setup.solver->name();
  const Dataset& d = *data;
  const bool invariant = config.objective.kind == ObjectiveKind::kInvariant;
  RestrictToPresentTriads(d, setup.model.get());
  r->prepared.triads = setup.model->triads();
  const bool ug = setup.uses_gravity = setup.model->UsesTriad(INCAL_TRIAD_GRAVITY);
  const bool ub = setup.uses_magnetic = setup.model->UsesTriad(INCAL_TRIAD_MAGNETIC);
  CheckReferenceField(config.reference, ug, ub, invariant, config.config_path);
  if (!invariant && !d.has_angles)
    throw DataError(d.path + ": the reference objective needs stand angles (inc, tf, azi); without them use "
                    "objective.kind: invariant");
  // The stand's directions once, for the checks and the reference objective.
  StandDirectionArrays directions;
  if (d.has_angles) {
    directions = AllStandDirections(d, config.reference.declination_deg, true, true, config.threads);
    CheckStandData(d, config.reference, ug, ub, {}, config.threads, &directions);
  }
  SelectFitStations(config, d, &setup, r);
  PrepareScales(config, d, &setup, r);
  BuildProblemTable(config, d, &directions, &setup, r);
  if (invariant) {
    setup.start = InvariantStart(setup, *r, &r->solve.start);
    FixInvariantGauge(&setup, r);
  }
  return setup;
}

SolveFunction MakeSolveFunction(const FitSetup& setup, FitResult* r) {
  return [&setup, r](const LeastSquaresProblem& lsq, std::vector<double>* xs) {
    std::vector<double> lower, upper;
    BuildBounds(*setup.model, setup.table, lsq.map(), *setup.config, *setup.solver, &lower, &upper);
    SolveContext ctx;
    bool stopped = false;
    const std::function<bool()>& stop = setup.config->stop_requested;
    ctx.on_iteration = [r, &stop, &stopped](int iteration, double cost) {
      r->solve.cost_history.push_back({static_cast<int>(r->solve.cost_history.size()) + 1, iteration, cost});
      stopped = stop && stop();
      return stopped ? 1 : 0;
    };
    incal_problem cp = lsq.CProblem(&ctx);
    if (!setup.config->bounds.empty()) {
      cp.lower = lower.data();
      cp.upper = upper.data();
    }
    incal_solve_summary sum = setup.solver->Solve(cp, xs->data());
    if (stopped) throw Interrupted();
    std::string msg = sum.message;
    const std::string last = ctx.LastError();
    if (!last.empty()) msg += " (last evaluation error: " + last + ")";
    std::snprintf(sum.message, sizeof sum.message, "%s", msg.c_str());
    return sum;
  };
}

incal_solve_summary SolveFit(const FitSetup& setup, const LeastSquaresProblem& problem, const SolveFunction& solve,
                             FitResult* r, std::vector<double>* x) {
  // The start, moved inside any bounds.
  std::vector<double> lower, upper;
  BuildBounds(*setup.model, setup.table, setup.map, *setup.config, *setup.solver, &lower, &upper);
  if (!setup.start.empty()) {
    *x = setup.map.ToFree(setup.start);  // r->start says from where
  } else {
    *x = setup.map.ToFree(r->prepared.initial);
    r->solve.start = "uniform scale";
    if (setup.model->linear_in_parameters() && LinearLeastSquaresStart(problem, x))
      r->solve.start = "linear least squares";
  }
  if (setup.config->start_perturbation > 0) PerturbStart(setup, x);
  for (size_t i = 0; i < x->size(); ++i) (*x)[i] = std::min(std::max((*x)[i], lower[i]), upper[i]);
  if (setup.config->strategy == Strategy::kStepwise) return SolveStepwise(setup, problem, solve, r, x);
  const incal_solve_summary summary = solve(problem, x);
  r->solve.iterations = summary.iterations;
  r->solve.cost_initial = summary.initial_cost;
  r->solve.cost_final = summary.final_cost;
  return summary;
}

RobustFit RobustStage(const FitSetup& setup, const LeastSquaresProblem& plain, const SolveFunction& solve,
                      FitResult* r, std::vector<double>* x, incal_solve_summary* summary) {
  RobustFit robust;
  const LossSpec& loss = setup.config->objective.loss;
  if (loss.kind == LossKind::kNone || summary->status == INCAL_SOLVE_FAILED) return robust;
  // Scales from the plain fit's residuals (MAD per group).
  std::vector<double> res(plain.num_residuals());
  plain.Residuals(x->data(), res.data());
  for (size_t k = 0; k < r->prepared.residual_groups.size(); ++k) {
    std::vector<double> a;
    for (size_t i = plain.GroupOffset(k); i < plain.GroupOffset(k + 1); ++i) a.push_back(std::fabs(res[i]));
    const double mad = 1.4826 * Median(a);
    r->robust.noise.push_back(mad * r->prepared.residual_groups[k].sigma);
    robust.scales.push_back(loss.scale * (mad > 0 ? mad : 1e-300));
  }
  robust.objective = MakeRobustObjective(*setup.objective, loss, robust.scales);
  robust.problem = setup.Problem(*robust.objective, plain.map());
  r->robust.plain_iterations = summary->iterations;
  r->robust.plain_cost = summary->final_cost;
  *summary = solve(*robust.problem, x);
  r->solve.iterations += summary->iterations;
  r->solve.cost_final = summary->final_cost;
  return robust;
}

void AssessFit(const FitSetup& setup, const LeastSquaresProblem& plain, const RobustFit& robust,
               const incal_solve_summary& summary, const std::vector<double>& x, FitResult* r) {
  FitAssessment& a = r->assessment;
  const LeastSquaresProblem& final_problem = robust.problem ? *robust.problem : plain;
  r->status = summary.status == INCAL_SOLVE_CONVERGED       ? FitStatus::kConverged
              : summary.status == INCAL_SOLVE_NOT_CONVERGED ? FitStatus::kNotConverged
                                                            : FitStatus::kFailed;
  r->status_message = summary.message;
  a.final_params = setup.map.ToFull(x.data());
  a.free_names.clear();
  for (size_t i = 0; i < setup.map.free_index.size(); ++i)
    if (setup.map.free_index[i] >= 0) a.free_names.push_back(setup.table.names[i]);

  const std::vector<GroupNormalEquations> ne = final_problem.NormalEquationsByGroup(x.data());
  Eigen::MatrixXd jtj = Eigen::MatrixXd::Zero(x.size(), x.size());
  for (const auto& g : ne) jtj += g.jtj;
  a.identifiability = AnalyseIdentifiability(jtj, a.free_names);
  a.uncertainty = Uncertainty();
  a.weak_by_sigma.clear();
  if (a.identifiability.rank < x.size()) {
    std::string weak;
    for (size_t i : a.identifiability.weak) weak += (weak.empty() ? "" : ", ") + a.free_names[i];
    r->status = FitStatus::kFailed;
    r->status_message = "rank-deficient: " + std::to_string(x.size() - a.identifiability.rank) +
                        " direction(s) not determined by the data, involving " + weak +
                        "; solver said: " + r->status_message;
    return;
  }
  a.uncertainty =
      robust.problem ? EstimateRobustUncertainty(plain, x.data(), setup.config->objective.loss.kind, robust.scales)
                     : EstimateUncertainty(ne);
  if (!a.uncertainty.valid) return;
  a.weak_by_sigma = FindWeakCoefficients(setup.table, setup.map, a.uncertainty.sigma, r->prepared.initial,
                                         setup.model->num_parameters(), setup.config->reference,
                                         setup.config->weak_limits, setup.temperature_span);
  if (a.weak_by_sigma.empty()) return;
  std::string list;
  for (const auto& w : a.weak_by_sigma) list += (list.empty() ? "" : "; ") + setup.table.names[w.index] + ": " + w.reason;
  r->status = FitStatus::kFailed;
  r->status_message = "weak: " + std::to_string(a.weak_by_sigma.size()) +
                      " coefficient(s) not determined usefully by the data (model.weak_limits): " + list +
                      "; solver said: " + r->status_message;
}

BeforeState EvaluateBefore(const FitSetup& setup, const std::vector<double>& initial,
                           const std::vector<bool>& is_holdout, const ReferenceField& reference) {
  const bool ub = setup.uses_magnetic;
  StationErrorsAndQc e = EvaluateErrorsAndQc(*setup.model, initial, *setup.data, reference,
                                             setup.config->min_inclination_deg, setup.temperature.get(), ub);
  BeforeState out;
  out.fit = SummariseErrors(e.errors, ub, is_holdout, false);
  out.holdout = SummariseErrors(e.errors, ub, is_holdout, true);
  out.qc = e.qc;
  out.errors = std::move(e.errors);
  return out;
}

namespace {

// Stations beyond evaluation.max_normalised_residual: noise does not put a
// station there (docs/decisions.md, "Outlier stations"); a wrong reading or
// stand position does, and without a robust loss it bends the fit.
void JudgeOutliers(const FitSetup& setup, FitResult* r) {
  const FitConfig& config = *setup.config;
  const double limit = config.max_normalised_residual;
  if (!(limit > 0)) return;
  std::vector<FlaggedResidual> beyond =
      LargestResiduals(r->evaluation.normalised_g, r->evaluation.normalised_b, *setup.data, r->prepared.is_holdout,
                       static_cast<size_t>(-1), limit);
  if (beyond.empty()) return;
  if (config.objective.loss.kind != LossKind::kNone) {
    r->evaluation.down_weighted = std::move(beyond);
    return;
  }
  const FlaggedResidual& worst = beyond.front();
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "%s: station %s (%s) is %.0f noise sigmas from its %s reference after the fit, where clean data "
                "stay below about 5 (the limit is %g, evaluation.max_normalised_residual)",
                setup.data->Where(worst.index).c_str(), worst.station.c_str(), worst.holdout ? "held out" : "fitted",
                worst.normalised, ToString(worst.triad), limit);
  std::string others;
  if (beyond.size() > 1) others = " (and " + std::to_string(beyond.size() - 1) + " more beyond the limit)";
  // A few stations far off are wrong data; many are a model that does not
  // describe the sensors (or a noise far from the normal).
  const size_t blocks = r->evaluation.normalised_g.size() + r->evaluation.normalised_b.size();
  const bool many = beyond.size() > std::max<size_t>(3, blocks / 20);
  const std::string why =
      many ? "; so many stations this far off suggest a model that does not describe these sensors (see incal "
             "compare) or heavy-tailed noise, rather than bad stations; a robust loss (objective.loss: {kind: "
             "cauchy, scale: 3}) would down-weight them"
           : "; its reading or stand angles are wrong: remove or correct it, or fit with a robust loss "
             "(objective.loss: {kind: cauchy, scale: 3}), which down-weights it";
  r->status = FitStatus::kFailed;
  r->status_message = std::string(buf) + others + why + ". Fit: " + r->status_message;
}

// A fitted station still half a field away from its reference cannot be a
// calibration error: a wrong reading or stand position that the fit bent
// itself around. Its result is not usable.
void FailFarStation(const Dataset& d, const ReferenceResiduals& res, FitResult* r) {
  const size_t s = res.far_station;
  char buf[200];
  std::snprintf(buf, sizeof buf, "%s: station %s is %.2f of the %s field away from its reference after the fit",
                d.Where(s).c_str(), d.station[s].c_str(), res.far_fraction, res.far_gravity ? "gravity" : "magnetic");
  r->status = FitStatus::kFailed;
  r->status_message = std::string(buf) + "; its reading or stand angles are wrong (a calibration moves the field "
                      "by a few percent at most); remove or correct it. Fit: " + r->status_message;
}

// The "before" state: Fit()'s early start when it made one, else here (on a
// second thread when there is one).
std::future<BeforeState>* StartBefore(const FitSetup& setup, const FitResult* r, std::future<BeforeState>* early,
                                      std::future<BeforeState>* here) {
  if (early && early->valid()) return early;
  const ReferenceField reference = r->evaluation.reference;
  auto stage = [&setup, r, reference] {
    return EvaluateBefore(setup, r->prepared.initial, r->prepared.is_holdout, reference);
  };
  *here = std::async(setup.config->threads > 1 ? std::launch::async : std::launch::deferred, stage);
  return here;
}

}  // namespace

void EvaluateFit(const FitSetup& setup, FitResult* r, std::future<BeforeState>* early) {
  FitEvaluation& e = r->evaluation;
  const FitConfig& config = *setup.config;
  e.reference = EstimatedReference(setup.table, r->assessment.final_params, config.reference);
  const Dataset& d = *setup.data;
  const Model& model = *setup.model;
  const bool ub = setup.uses_magnetic;
  // Before and after are independent (and a model's evaluate is reentrant):
  // on two threads when there are two.
  std::future<BeforeState> here;
  std::future<BeforeState>* before = StartBefore(setup, r, early, &here);
  try {
    e.after = EvaluateStations(model, r->assessment.final_params, d, e.reference, config.min_inclination_deg,
                               setup.temperature.get(), config.threads);
  } catch (...) {
    if (before->valid()) before->wait();
    throw;
  }
  BeforeState b = before->get();
  e.before_fit = b.fit;
  e.before_holdout = b.holdout;
  e.qc_before = b.qc;
  e.before_errors = std::move(b.errors);
  e.after_fit = SummariseErrors(e.after.errors, ub, r->prepared.is_holdout, false);
  e.after_holdout = SummariseErrors(e.after.errors, ub, r->prepared.is_holdout, true);
  // The field QC meanwhile on its own thread (both only read the results).
  std::future<FieldQc> qc = std::async(config.threads > 1 ? std::launch::async : std::launch::deferred,
                                       [&e, ub] { return ComputeQc(e.after, e.reference, ub); });
  // The invariant objective judges each station by its magnitudes alone
  // (the stand angles, where present, only evaluate the result).
  ResidualOptions options;
  const bool ug = setup.uses_gravity;
  options.gravity = ug;
  options.magnetic = ub;
  options.by_vector = config.objective.kind == ObjectiveKind::kReference;
  options.threads = config.threads;
  ReferenceResiduals res = ResidualsAgainstReference(e.after, d, e.reference, r->prepared.is_holdout, options);
  e.qc_after = qc.get();
  e.normalised_g = std::move(res.normalised_g);
  e.normalised_b = std::move(res.normalised_b);
  e.largest_residuals = LargestResiduals(e.normalised_g, e.normalised_b, d, r->prepared.is_holdout, 10);
  if (res.has_far) {
    FailFarStation(d, res, r);
  } else {
    JudgeOutliers(setup, r);
  }
  if (ug) e.residual_rms_gravity = res.rms_g;
  if (ub) e.residual_rms_magnetic = res.rms_b;
}

}  // namespace incal
