#include "fit/stepwise.h"

#include <algorithm>
#include <cstdio>

#include "base/errors.h"

namespace incal {

std::vector<std::vector<size_t>> StepwiseSteps(const Model& model, const CoefficientTable& t, const std::string& cfg) {
  std::vector<std::vector<size_t>> steps;
  for (int group : {INCAL_GROUP_GRAVITY, INCAL_GROUP_MAGNETIC})
    for (int axis = 0; axis < 3; ++axis) {
      std::vector<size_t> step;
      bool has_scale = false;
      for (size_t i = 0; i < t.names.size(); ++i) {
        const int k = t.kinds[i];
        if (t.groups[i] != group || t.axes[i] != axis) continue;
        if (k != INCAL_KIND_SCALE && k != INCAL_KIND_BIAS && k != INCAL_KIND_NONLINEAR) continue;
        step.push_back(i);
        has_scale |= k == INCAL_KIND_SCALE;
      }
      const bool uses = model.UsesTriad(group == INCAL_GROUP_GRAVITY ? INCAL_TRIAD_GRAVITY : INCAL_TRIAD_MAGNETIC);
      if (uses && !has_scale)
        throw ConfigError(cfg + ": strategy: stepwise needs a per-axis scale coefficient for every sensor; model '" +
                          model.name() + "' has none for the " + GroupName(group) + " " + "xyz"[axis] +
                          " axis (a full matrix cannot be fitted sensor by sensor; use strategy: joint)");
      if (!step.empty()) steps.push_back(step);
    }
  for (int pass = 0; pass < 3; ++pass) {
    std::vector<size_t> step;
    for (size_t i = 0; i < t.names.size(); ++i) {
      const bool angle = t.kinds[i] == INCAL_KIND_ANGLE;
      if ((pass == 0 && angle && t.groups[i] == INCAL_GROUP_GRAVITY) ||
          (pass == 1 && angle && t.groups[i] == INCAL_GROUP_MAGNETIC) ||
          (pass == 2 && t.groups[i] == INCAL_GROUP_ALIGNMENT))
        step.push_back(i);
    }
    if (!step.empty()) steps.push_back(step);
  }
  std::vector<bool> covered(t.names.size(), false);
  for (const auto& st : steps)
    for (size_t i : st) covered[i] = true;
  for (size_t i = 0; i < covered.size(); ++i)
    if (!covered[i])
      throw ConfigError(cfg + ": strategy: stepwise has no step for coefficient '" + t.names[i] + "' of model '" +
                        model.name() + "'; use strategy: joint");
  return steps;
}

incal_solve_summary SolveStepwise(const FitSetup& setup, const LeastSquaresProblem& problem, const SolveFunction& solve,
                                  FitResult* r, std::vector<double>* x) {
  const ParameterMap& map = setup.map;
  const std::vector<std::vector<size_t>> steps = StepwiseSteps(*setup.model, setup.table, setup.config->config_path);
  std::vector<double> full = map.ToFull(x->data());
  incal_solve_summary summary{};
  r->solve.iterations = 0;
  for (size_t st = 0; st < steps.size(); ++st) {
    ParameterMap sub = ParameterMap::AllFree(full);
    for (size_t i = 0; i < full.size(); ++i)
      if (map.free_index[i] < 0 || std::find(steps[st].begin(), steps[st].end(), i) == steps[st].end()) sub.Fix(i);
    if (sub.num_free == 0) continue;
    auto step_problem = setup.Problem(*setup.objective, sub);
    std::vector<double> xs = sub.ToFree(full);
    const incal_solve_summary ss = solve(*step_problem, &xs);
    if (st == 0) r->solve.cost_initial = ss.initial_cost;
    r->solve.iterations += ss.iterations;
    full = sub.ToFull(xs.data());
    summary = ss;
    if (ss.status != INCAL_SOLVE_CONVERGED) break;
  }
  *x = map.ToFree(full);
  summary.final_cost = 0;
  for (const auto& g : problem.NormalEquationsByGroup(x->data())) summary.final_cost += 0.5 * g.rss;
  r->solve.cost_final = summary.final_cost;
  std::snprintf(summary.message, sizeof summary.message, "stepwise, %zu steps; last step: %.400s", steps.size(),
                std::string(summary.message).c_str());
  return summary;
}

}  // namespace incal
