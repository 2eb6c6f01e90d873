#include "fit/fit.h"

#include <chrono>
#include <future>
#include <numeric>
#include <random>
#include <unordered_map>

#include "base/errors.h"
#include "fit/fit_parameters.h"
#include "fit/fit_stages.h"
#include "fit/static_fit.h"
#include "plugin_host/coefficient_units.h"

namespace incal {
namespace {
FitResult RunFit(const FitConfig& config, const PluginRegistry& plugins, std::shared_ptr<Dataset> data,
                 std::shared_ptr<Model> model);
}  // namespace

int FitResult::ExitCode() const {
  if (status != FitStatus::kConverged) return kExitNotConverged;
  if (assessment.identifiability.rank < assessment.free_names.size()) return kExitNotConverged;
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
      std::unordered_map<std::string, std::vector<size_t>> by_id;
      for (size_t s = 0; s < data.size(); ++s) by_id[data.station[s]].push_back(s);
      for (const auto& id : spec.stations) {
        auto it = by_id.find(id);
        if (it == by_id.end())
          throw ConfigError("evaluation.holdout.stations: station '" + id + "' is not in " + data.path);
        for (size_t s : it->second) h[s] = true;
      }
      break;
    }
    case HoldoutSpec::kMask:
      if (spec.mask.size() != data.size())
        throw ConfigError("evaluation.holdout: a mask of " + std::to_string(spec.mask.size()) +
                          " stations for a dataset of " + std::to_string(data.size()));
      h = spec.mask;
      break;
  }
  return h;
}


void CheckFitConfig(const FitConfig& config, const PluginRegistry& plugins) {
  std::string error;
  if (!config.IsValid(&error)) throw ConfigError(error);
  const std::shared_ptr<Model> model_made = MakeModel(config, plugins);
  const std::unique_ptr<Solver> solver_made = MakeSolver(config, plugins);
  const Model& model = *model_made;
  const Solver& solver = *solver_made;
  const CoefficientTable table = MakeTable(model, config.temperature.order);
  std::vector<double> p0 = model.Nominal(1.0, 1.0);
  p0.resize(table.names.size(), 0.0);
  const ParameterMap map = BuildParameterMap(model, table, p0, config);
  std::vector<double> lower, upper;
  BuildBounds(model, table, map, config, solver, &lower, &upper);
}

FitResult Fit(const FitConfig& config, const PluginRegistry& plugins) {
  const auto t0 = std::chrono::steady_clock::now();
  std::string error;
  if (!config.IsValid(&error)) throw ConfigError(error);
  if (config.dataset.path.empty()) throw ConfigError(config.config_path + ": dataset.path: missing");
  // Which columns are required depends on the model: made first, and used
  // by the fit itself.
  auto model = MakeModel(config, plugins);
  DatasetRequirements need;
  // A model of both triads fits whichever the data hold (PrepareFit says
  // if neither); a single-triad model needs its own.
  const bool both = model->UsesTriad(INCAL_TRIAD_GRAVITY) && model->UsesTriad(INCAL_TRIAD_MAGNETIC);
  need.gravity = !both && model->UsesTriad(INCAL_TRIAD_GRAVITY);
  need.magnetic = !both && model->UsesTriad(INCAL_TRIAD_MAGNETIC);
  need.angles = false;  // read when present; PrepareFit says what the objective needs
  need.temp = config.temperature.order > 0;
  auto data = std::make_shared<Dataset>(ReadDataset(config.dataset, need, config.threads));
  FitResult r = config.static_intervals.enabled ? FitTimeSeries(config, plugins, *data)
                                                : RunFit(config, plugins, data, model);
  r.time_total_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

namespace {

void ReportCoefficients(const FitSetup& setup, FitResult* r) {
  const size_t P = setup.model->num_parameters();
  std::vector<std::string> weak_names;
  for (size_t i : r->assessment.identifiability.weak) weak_names.push_back(r->assessment.free_names[i]);
  for (size_t i = 0; i < r->assessment.final_params.size(); ++i) {
    CoefficientReport c;
    c.name = setup.table.names[i];
    if (i < setup.table.model_size) {
      c.group = GroupOf(setup.table.groups[i]);
      c.kind = KindOf(setup.table.kinds[i]);
      c.unit = CoefficientUnit(setup.table.kinds[i], setup.table.groups[i], static_cast<int>(i / P),
                               setup.config->reference);
    } else {  // objective.estimate
      c.group = CoefficientGroup::kReference;
      c.kind = CoefficientKind::kReference;
      c.unit = c.name == "G_ref" ? GravityUnit(setup.config->reference) : c.name == "B_ref" ? "nT" : "deg";
    }
    c.value = r->assessment.final_params[i];
    c.fixed = setup.map.free_index[i] < 0;
    c.unused = std::find(r->prepared.unused.begin(), r->prepared.unused.end(), c.name) != r->prepared.unused.end();
    c.gauge = std::find(r->prepared.gauge_fixed.begin(), r->prepared.gauge_fixed.end(), c.name) !=
              r->prepared.gauge_fixed.end();
    if (!c.fixed && r->assessment.uncertainty.valid) c.sigma = r->assessment.uncertainty.sigma[setup.map.free_index[i]];
    c.weak = std::find(weak_names.begin(), weak_names.end(), c.name) != weak_names.end();
    if (c.weak) c.weak_reason = "in a direction the data do not determine (rank)";
    for (const auto& w : r->assessment.weak_by_sigma)
      if (w.index == i) c.weak = true, c.weak_reason = w.reason;
    r->coefficients.push_back(c);
  }
}

// Fit() with the model already made (or null: made in PrepareFit).
FitResult RunFit(const FitConfig& config, const PluginRegistry& plugins, std::shared_ptr<Dataset> data,
                 std::shared_ptr<Model> model) {
  const auto t0 = std::chrono::steady_clock::now();
  FitResult r;
  FitSetup setup = PrepareFit(config, plugins, data, &r, std::move(model));
  const SolveFunction solve = MakeSolveFunction(setup, &r);
  // The uncalibrated state needs nothing from the solve (unless the
  // reference totals are estimated): on a second thread meanwhile.
  std::future<BeforeState> before;
  if (config.threads > 1 && !config.objective.estimate.any()) {
    const std::vector<bool> holdout = r.prepared.is_holdout;
    before = std::async(std::launch::async, [&setup, &r, holdout] {
      return EvaluateBefore(setup, r.prepared.initial, holdout, setup.config->reference);
    });
  }
  auto check_stop = [&config] {
    if (config.stop_requested && config.stop_requested()) throw Interrupted();
  };
  for (;;) {
    check_stop();
    r.solve.cost_history.clear();
    r.robust.noise.clear();
    auto problem = setup.Problem(*setup.objective, setup.map);
    if (problem->num_residuals() < problem->num_parameters())
      throw DataError(data->path + ": " + std::to_string(setup.fit_stations.size()) + " fit stations give " +
                      std::to_string(problem->num_residuals()) + " residuals, fewer than the " +
                      std::to_string(problem->num_parameters()) + " free coefficients of model '" +
                      setup.model->name() + "'");
    const auto tf0 = std::chrono::steady_clock::now();
    std::vector<double> x;
    incal_solve_summary summary = SolveFit(setup, *problem, solve, &r, &x);
    const RobustFit robust = RobustStage(setup, *problem, solve, &r, &x, &summary);
    r.time_fit_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - tf0).count();
    AssessFit(setup, *problem, robust, summary, x, &r);
    // allow_weak: hold one more coefficient at nominal and fit again, the
    // rank's weak directions first (from the highest-order end), then the
    // coefficient whose sigma most exceeds its limit.
    const bool rank_deficient = r.assessment.identifiability.rank < x.size();
    if (!config.allow_weak || (!rank_deficient && r.assessment.weak_by_sigma.empty())) break;
    const size_t fix = rank_deficient ? CoefficientToFix(r.assessment.identifiability, setup.map)
                                      : r.assessment.weak_by_sigma.front().index;
    r.assessment.fixed_weak.push_back(setup.table.names[fix]);
    setup.map.Fix(fix);
    if (setup.map.num_free == 0)
      throw DataError(data->path + ": allow_weak fixed every coefficient of model '" + setup.model->name() +
                      "'; the data determine none of them");
  }
  setup.objective.reset();  // its reference vectors are not needed for the per-station results
  std::vector<size_t>().swap(setup.fit_stations);  // nor the fit stations' indices (r.is_holdout says)
  if (!r.assessment.fixed_weak.empty() && r.status != FitStatus::kFailed) {
    std::string list;
    for (const auto& n : r.assessment.fixed_weak) list += (list.empty() ? "" : ", ") + n;
    r.status_message += "; fixed at nominal because the data do not determine them (allow_weak): " + list;
  }
  ReportCoefficients(setup, &r);
  check_stop();
  EvaluateFit(setup, &r, &before);
  r.time_total_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace

FitResult Fit(const FitConfig& config, const PluginRegistry& plugins, std::shared_ptr<Dataset> data) {
  return RunFit(config, plugins, std::move(data), nullptr);
}

}  // namespace incal
