#include "fit/fit_parameters.h"

#include <algorithm>
#include <cmath>

#include "base/errors.h"
#include "base/text_match.h"
#include "io/yaml_util.h"
#include "plugin_host/temperature_terms.h"

namespace incal {

CoefficientTable MakeTable(const Model& model, int temperature_order) {
  CoefficientTable t;
  t.names = TemperatureTerms::Names(model.parameter_names(), temperature_order);
  for (int k = 0; k <= temperature_order; ++k)
    for (size_t i = 0; i < model.num_parameters(); ++i) {
      t.groups.push_back(model.group(i));
      t.kinds.push_back(model.kind(i));
      t.axes.push_back(model.axis(i));
    }
  return t;
}

namespace {

// The coefficients a `model.fixed` or `solver.bounds` entry names: one
// coefficient by name, or every coefficient of a group. ConfigError at
// `where` (with a suggestion) when it names nothing.
std::vector<size_t> MatchNameOrGroup(const Model& model, const CoefficientTable& table, const std::string& item,
                                     const std::string& where) {
  std::vector<size_t> out;
  for (size_t i = 0; i < table.names.size(); ++i)
    if (table.names[i] == item || GroupName(table.groups[i]) == item) out.push_back(i);
  if (!out.empty()) return out;
  std::vector<std::string> candidates = table.names;
  for (const char* g : {"gravity", "magnetic", "alignment", "rate"}) candidates.emplace_back(g);
  throw ConfigError(where + ": '" + item + "' is neither a coefficient of model '" + model.name() +
                    "' nor a group (gravity, magnetic, alignment, rate)" + DidYouMean(item, candidates));
}

}  // namespace

ParameterMap BuildParameterMap(const Model& model, const CoefficientTable& table, const std::vector<double>& p0,
                               const FitConfig& config) {
  ParameterMap map = ParameterMap::AllFree(p0);
  for (size_t f = 0; f < config.fixed.size(); ++f)
    for (size_t i : MatchNameOrGroup(model, table, config.fixed[f],
                                     config.config_path + ": model.fixed[" + std::to_string(f) + "]"))
      map.Fix(i);
  if (map.num_free == 0)
    throw ConfigError(config.config_path + ": model.fixed: every coefficient of model '" + model.name() +
                      "' is fixed; nothing is left to fit");
  return map;
}

void BuildBounds(const Model& model, const CoefficientTable& table, const ParameterMap& map, const FitConfig& config,
                 const Solver& solver, std::vector<double>* lower, std::vector<double>* upper) {
  lower->assign(map.num_free, -INFINITY);
  upper->assign(map.num_free, INFINITY);
  if (config.bounds.empty()) return;
  const std::string& cfg = config.config_path;
  if (!solver.supports_bounds())
    throw ConfigError(cfg + ": solver.bounds: solver '" + solver.name() +
                      "' does not support bounds; use ceres-lm or ipopt");
  for (const BoundSpec& b : config.bounds) {
    const std::string path = cfg + ": solver.bounds." + b.target;
    for (size_t i : MatchNameOrGroup(model, table, b.target, path)) {
      if (map.free_index[i] < 0) {
        if (table.names[i] == b.target) throw ConfigError(path + ": the coefficient is fixed (model.fixed)");
        continue;
      }
      (*lower)[map.free_index[i]] = b.lower;
      (*upper)[map.free_index[i]] = b.upper;
    }
  }
}

size_t CoefficientToFix(const Identifiability& id, const ParameterMap& map) {
  const std::vector<double>& v = id.weak_vectors.front();
  double vmax = 0;
  for (double e : v) vmax = std::max(vmax, std::fabs(e));
  size_t chosen_free = 0;
  for (size_t i = 0; i < v.size(); ++i)
    if (std::fabs(v[i]) >= 0.5 * vmax) chosen_free = i;
  for (size_t k = 0; k < map.free_index.size(); ++k)
    if (map.free_index[k] == static_cast<int>(chosen_free)) return k;
  return 0;
}

}  // namespace incal
