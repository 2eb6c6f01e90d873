// Which coefficients a fit solves for: the model's, expanded by temperature
// terms, minus those held fixed, with optional bounds.
#ifndef INCAL_FIT_PARAMETERS_H_
#define INCAL_FIT_PARAMETERS_H_

#include <string>
#include <vector>

#include "fit/fit_config.h"
#include "plugin_host/model.h"
#include "plugin_host/solver.h"
#include "problem/covariance.h"
#include "problem/least_squares_problem.h"

namespace incal {

// The fitted coefficient vector: the model's, expanded by temperature terms
// ([p0; p1; p2], see temperature_terms.h), with each entry's group and kind.
struct CoefficientTable {
  size_t model_size = 0;  // the model's (expanded) coefficients; the objective's reference ones follow
  std::vector<std::string> names;
  std::vector<int> groups;
  std::vector<int> kinds;
  std::vector<int> axes;  // sensor axis, -1 for none
};
CoefficientTable MakeTable(const Model& model, int temperature_order);

// model.fixed: names or groups held at their value in p0 (ConfigError, with
// a suggestion, for anything else).
ParameterMap BuildParameterMap(const Model& model, const CoefficientTable& table, const std::vector<double>& p0,
                               const FitConfig& config);

// solver.bounds per free coefficient (-inf / +inf where none).
void BuildBounds(const Model& model, const CoefficientTable& table, const ParameterMap& map, const FitConfig& config,
                 const Solver& solver, std::vector<double>* lower, std::vector<double>* upper);

// allow_weak: the coefficient (full index) to hold at nominal for the first
// weak direction: among those with at least half the largest component, the
// last in coefficient order, so higher-order terms (temperature, nonlinear)
// go before base ones.
size_t CoefficientToFix(const Identifiability& id, const ParameterMap& map);

}  // namespace incal

#endif  // INCAL_FIT_PARAMETERS_H_
