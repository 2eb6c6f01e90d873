#include "incal/fit.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <numeric>
#include <random>
#include <set>

#include "incal/errors.h"
#include "incal/solver.h"
#include "incal/fit_parameters.h"
#include "incal/least_squares_problem.h"
#include "incal/objective.h"
#include "incal/stepwise.h"
#include "incal/yaml_util.h"

namespace incal {
namespace {

// reference total / median raw norm over the given stations.
double UniformScale(const std::vector<double>& raw, const std::vector<size_t>& stations, double total,
                    const std::string& what, const std::string& path) {
  std::vector<double> norms;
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


}  // namespace

int FitResult::ExitCode() const {
  if (status != "converged") return kExitNotConverged;
  if (identifiability.rank < free_names.size()) return kExitNotConverged;
  return kExitSuccess;
}

std::vector<bool> SelectHoldout(const HoldoutSpec& spec, const Dataset& data) {
  std::vector<bool> h(data.size(), false);
  switch (spec.kind) {
    case HoldoutSpec::kNone: break;
    case HoldoutSpec::kEvery:
      for (size_t s = spec.every - 1; s < data.size(); s += spec.every) h[s] = true;
      break;
    case HoldoutSpec::kFraction: {
      std::vector<size_t> order(data.size());
      std::iota(order.begin(), order.end(), 0);
      std::mt19937_64 rng(spec.seed);
      std::shuffle(order.begin(), order.end(), rng);
      const size_t k = static_cast<size_t>(std::llround(spec.fraction * data.size()));
      for (size_t i = 0; i < k; ++i) h[order[i]] = true;
      break;
    }
    case HoldoutSpec::kStations: {
      for (const auto& id : spec.stations) {
        bool found = false;
        for (size_t s = 0; s < data.size(); ++s)
          if (data.station[s] == id) h[s] = found = true;
        if (!found)
          throw ConfigError("evaluation.holdout.stations: station '" + id + "' is not in " + data.path);
      }
      break;
    }
  }
  return h;
}


FitResult Fit(const FitConfig& config, const PluginRegistry& plugins) {
  const auto t0 = std::chrono::steady_clock::now();
  // Requirements depend on the model, so create it first to read its triads.
  Model probe(plugins.Find(INCAL_PLUGIN_MODEL, config.model.plugin, config.config_path + ": model.plugin"),
              config.model.options, config.config_path + ": model.options");
  DatasetRequirements need;
  need.gravity = probe.UsesTriad(INCAL_TRIAD_GRAVITY);
  need.magnetic = probe.UsesTriad(INCAL_TRIAD_MAGNETIC);
  need.angles = config.objective.kind == "reference";
  need.temp = config.temperature.order > 0;
  auto data = std::make_shared<Dataset>(ReadDataset(config.dataset, need));
  FitResult r = Fit(config, plugins, data);
  r.time_total_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

FitResult Fit(const FitConfig& config, const PluginRegistry& plugins, std::shared_ptr<Dataset> data) {
  const auto t0 = std::chrono::steady_clock::now();
  FitResult r;
  r.config = config;
  r.data = data;
  const std::string& cfg = config.config_path;
  r.model = std::make_shared<Model>(plugins.Find(INCAL_PLUGIN_MODEL, config.model.plugin, cfg + ": model.plugin"),
                                    config.model.options, cfg + ": model.options");
  Solver solver(plugins.Find(INCAL_PLUGIN_SOLVER, config.solver.plugin, cfg + ": solver.plugin"),
                config.solver.options, cfg + ": solver.options");
  r.solver = solver.name();
  Model& model = *r.model;
  const Dataset& d = *data;
  const bool ug = model.UsesTriad(INCAL_TRIAD_GRAVITY), ub = model.UsesTriad(INCAL_TRIAD_MAGNETIC);
  if ((ug && !d.has_gravity) || (ub && !d.has_magnetic))
    throw DataError(d.path + ": model '" + model.name() + "' needs " + (ug && !d.has_gravity ? "gx, gy, gz" : "bx, by, bz") +
                    " columns");
  if (!d.has_angles) throw DataError(d.path + ": the reference objective needs stand angles (inc, tf, azi)");
  for (size_t s = 0; s < d.size(); ++s)
    if (d.angles[s].inc_deg < 0 || d.angles[s].inc_deg > 180)
      throw DataError(d.path + ":" + std::to_string(d.line[s]) + ": column 'inc': " +
                      std::to_string(d.angles[s].inc_deg) + " is outside [0, 180] degrees");

  r.is_holdout = SelectHoldout(config.holdout, d);
  std::vector<size_t> fit_idx;
  for (size_t s = 0; s < d.size(); ++s)
    if (!r.is_holdout[s]) fit_idx.push_back(s);
  r.fit_stations = fit_idx.size();
  r.holdout_stations = d.size() - fit_idx.size();

  model.Prepare(ug ? d.raw_g.data() : nullptr, ub ? d.raw_b.data() : nullptr, d.size());
  r.constant_names = model.constant_names();
  r.constants = model.constants();
  r.scale_g = ug ? UniformScale(d.raw_g, fit_idx, config.reference.gravity, "accelerometer", d.path) : 1.0;
  r.scale_b = ub ? UniformScale(d.raw_b, fit_idx, config.reference.field_nT, "magnetometer", d.path) : 1.0;
  r.initial = model.Nominal(r.scale_g, r.scale_b);
  std::unique_ptr<TemperatureTerms> temperature;
  if (config.temperature.order > 0) {
    if (!d.has_temp)
      throw DataError(d.path + ": model.temperature needs a 'temp' column (degrees C)" +
                      std::string(config.dataset.columns.count("temp") ? "; check dataset.columns.temp" : ""));
    temperature = std::make_unique<TemperatureTerms>(config.temperature, d.temp, model.num_parameters());
    r.initial.resize(temperature->expanded_parameters(), 0.0);  // no temperature dependence to start with
  }
  const CoefficientTable table = MakeTable(model, config.temperature.order);

  ParameterMap map = BuildParameterMap(model, table, r.initial, config);
  auto objective = MakeReferenceObjective(d, config.reference, config.objective, ug, ub);
  r.residual_groups = objective->groups();
  // With allow_weak, coefficients in weak directions are fixed at nominal
  // one at a time (from the highest-order end) and the fit is repeated.
  for (;;) {
    r.free_names.clear();
    r.cost_history.clear();
    r.robust_noise.clear();
    LeastSquaresProblem problem(d, model, *objective, fit_idx, map, temperature.get());
    if (problem.num_residuals() < problem.num_parameters())
      throw DataError(d.path + ": " + std::to_string(fit_idx.size()) + " fit stations give " +
                      std::to_string(problem.num_residuals()) + " residuals, fewer than the " +
                      std::to_string(problem.num_parameters()) + " free coefficients of model '" + model.name() + "'");
    for (size_t i = 0; i < map.free_index.size(); ++i)
      if (map.free_index[i] >= 0) r.free_names.push_back(table.names[i]);

    // Solve, from the initial guess moved inside any bounds.
    std::vector<double> lower, upper;
    BuildBounds(model, table, map, config, solver, &lower, &upper);
    std::vector<double> x = map.ToFree(r.initial);
    r.start = "uniform scale";
    if (model.linear_in_parameters() && LinearLeastSquaresStart(problem, &x)) r.start = "linear least squares";
    for (size_t i = 0; i < x.size(); ++i) x[i] = std::min(std::max(x[i], lower[i]), upper[i]);
    auto solve = [&](const LeastSquaresProblem& lsq, std::vector<double>* xs) {
      SolveContext ctx;
      ctx.on_iteration = [&](int iteration, double cost) {
        r.cost_history.push_back({static_cast<int>(r.cost_history.size()) + 1, iteration, cost});
        return 0;
      };
      incal_problem cp = lsq.CProblem(&ctx);
      if (!config.bounds.empty()) {
        cp.lower = lower.data();
        cp.upper = upper.data();
      }
      incal_solve_summary sum = solver.Solve(cp, xs->data());
      std::string msg = sum.message;
      if (!ctx.last_error.empty()) msg += " (last evaluation error: " + ctx.last_error + ")";
      std::snprintf(sum.message, sizeof sum.message, "%s", msg.c_str());
      return sum;
    };
    const auto tf0 = std::chrono::steady_clock::now();
    incal_solve_summary summary{};
    if (config.strategy == "stepwise") {
      // Each step minimises the same residuals over its own coefficients,
      // the others held at their current values.
      const std::vector<std::vector<size_t>> steps = StepwiseSteps(model, table, config.config_path);
      std::vector<double> full = map.ToFull(x.data());
      r.iterations = 0;
      for (size_t st = 0; st < steps.size(); ++st) {
        ParameterMap sub = ParameterMap::AllFree(full);
        for (size_t i = 0; i < full.size(); ++i)
          if (map.free_index[i] < 0 || std::find(steps[st].begin(), steps[st].end(), i) == steps[st].end()) sub.Fix(i);
        if (sub.num_free == 0) continue;
        LeastSquaresProblem step_problem(d, model, *objective, fit_idx, sub, temperature.get());
        std::vector<double> xs = sub.ToFree(full);
        const incal_solve_summary ss = solve(step_problem, &xs);
        if (st == 0) r.cost_initial = ss.initial_cost;
        r.iterations += ss.iterations;
        full = sub.ToFull(xs.data());
        summary = ss;
        if (ss.status != INCAL_SOLVE_CONVERGED) break;
      }
      x = map.ToFree(full);
      const auto ne_final = problem.NormalEquationsByGroup(x.data());
      summary.final_cost = 0;
      for (const auto& g : ne_final) summary.final_cost += 0.5 * g.rss;
      std::snprintf(summary.message, sizeof summary.message, "stepwise, %zu steps; last step: %.400s", steps.size(),
                    std::string(summary.message).c_str());
    } else {
      summary = solve(problem, &x);
      r.iterations = summary.iterations;
      r.cost_initial = summary.initial_cost;
    }

    // Robust loss: scales from the plain fit's residuals (MAD per group), then
    // the robust fit from the plain solution.
    std::unique_ptr<Objective> robust;
    std::unique_ptr<LeastSquaresProblem> robust_problem;
    if (config.objective.loss.kind != "none" && summary.status != INCAL_SOLVE_FAILED) {
      std::vector<double> res(problem.num_residuals());
      problem.Residuals(x.data(), res.data());
      std::vector<double> scales;
      for (size_t k = 0; k < r.residual_groups.size(); ++k) {
        std::vector<double> a;
        for (size_t i = problem.GroupOffset(k); i < problem.GroupOffset(k + 1); ++i) a.push_back(std::fabs(res[i]));
        const double mad = 1.4826 * Median(a);
        r.robust_noise.push_back(mad * r.residual_groups[k].sigma);
        scales.push_back(config.objective.loss.scale * (mad > 0 ? mad : 1e-300));
      }
      robust = MakeRobustObjective(*objective, config.objective.loss, scales);
      robust_problem = std::make_unique<LeastSquaresProblem>(d, model, *robust, fit_idx, map, temperature.get());
      r.plain_iterations = summary.iterations;
      r.plain_cost = summary.final_cost;
      summary = solve(*robust_problem, &x);
      r.iterations += summary.iterations;
    }
    const LeastSquaresProblem& final_problem = robust_problem ? *robust_problem : problem;
    r.time_fit_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - tf0).count();
    r.cost_final = summary.final_cost;
    r.status = summary.status == INCAL_SOLVE_CONVERGED       ? "converged"
               : summary.status == INCAL_SOLVE_NOT_CONVERGED ? "not_converged"
                                                             : "failed";
    r.status_message = summary.message;
    r.final_params = map.ToFull(x.data());

    // Uncertainty and identifiability at the solution.
    const std::vector<GroupNormalEquations> ne = final_problem.NormalEquationsByGroup(x.data());
    Eigen::MatrixXd jtj = Eigen::MatrixXd::Zero(x.size(), x.size());
    for (const auto& g : ne) jtj += g.jtj;
    r.identifiability = AnalyseIdentifiability(jtj, r.free_names);
    if (r.identifiability.rank < x.size()) {
      std::string weak;
      for (size_t i : r.identifiability.weak) weak += (weak.empty() ? "" : ", ") + r.free_names[i];
      r.status = "failed";
      r.status_message = "rank-deficient: " + std::to_string(x.size() - r.identifiability.rank) +
                         " direction(s) not determined by the data, involving " + weak + "; solver said: " +
                         r.status_message;
    } else {
      r.uncertainty = EstimateUncertainty(ne);
    }
    if (!config.allow_weak || r.identifiability.rank >= x.size()) break;
    const size_t fix = CoefficientToFix(r.identifiability, map);
    r.fixed_weak.push_back(table.names[fix]);
    map.Fix(fix);
  }
  objective.reset();  // its reference vectors are not needed for the per-station results
  if (!r.fixed_weak.empty() && r.status != "failed") {
    std::string list;
    for (const auto& n : r.fixed_weak) list += (list.empty() ? "" : ", ") + n;
    r.status_message += "; fixed at nominal because the data do not determine them (allow_weak): " + list;
  }
  for (size_t i = 0; i < r.final_params.size(); ++i) {
    CoefficientReport c;
    c.name = table.names[i];
    c.group = GroupName(table.groups[i]);
    c.value = r.final_params[i];
    c.fixed = map.free_index[i] < 0;
    if (!c.fixed && r.uncertainty.valid) c.sigma = r.uncertainty.sigma[map.free_index[i]];
    r.coefficients.push_back(c);
  }

  // Before/after on every station.
  {
    // Only the statistics of the uncalibrated state are kept.
    const StationResults before = EvaluateStations(model, r.initial, d, config.min_inclination_deg, temperature.get());
    r.before_fit = SummariseErrors(before.errors, ub, r.is_holdout, false);
    r.before_holdout = SummariseErrors(before.errors, ub, r.is_holdout, true);
    r.qc_before = ComputeQc(before, config.reference, ub);
  }
  r.after = EvaluateStations(model, r.final_params, d, config.min_inclination_deg, temperature.get());
  r.after_fit = SummariseErrors(r.after.errors, ub, r.is_holdout, false);
  r.after_holdout = SummariseErrors(r.after.errors, ub, r.is_holdout, true);
  r.qc_after = ComputeQc(r.after, config.reference, ub);
  r.largest_residuals = LargestResiduals(r.after, d, config.reference, r.is_holdout, ug, ub, 10);
  if (ug) r.residual_rms_gravity = ComponentRms(r.after, d, config.reference, fit_idx, true);
  if (ub) r.residual_rms_magnetic = ComponentRms(r.after, d, config.reference, fit_idx, false);
  r.time_total_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace incal
