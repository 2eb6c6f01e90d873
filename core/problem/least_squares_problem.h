// The least-squares problem a solver sees: free coefficients x, residuals
// r(x) and Jacobian J(x), built from a model, an objective, the fit stations
// and which coefficients are held fixed. Evaluation runs in batches of
// stations so the plugin boundary is crossed rarely, and the normal
// equations are accumulated batch by batch without ever storing J.
//
// Lifetimes: the dataset, model, objective and temperature terms given to
// the constructor are referenced, not copied; they must outlive the
// problem (and any incal_problem made from it).
// Errors: evaluation throws what the model's Evaluate throws (an Error with
// kExitNotConverged when the plugin reports a failure); the C callbacks
// of CProblem() catch it and hand it to the solver as an error return,
// with its text in the SolveContext.
// Threads: all evaluation methods are const and allocate their own scratch
// space, so one problem may be evaluated from several threads at once.
// set_threads() is not thread-safe: call it before the solve starts.
#ifndef INCAL_LEAST_SQUARES_PROBLEM_H_
#define INCAL_LEAST_SQUARES_PROBLEM_H_

#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "data/dataset.h"
#include "incal/plugin_abi.h"
#include "plugin_host/model.h"
#include "plugin_host/temperature_terms.h"
#include "problem/objective.h"

namespace incal {

// Which coefficients are free; fixed ones keep their value in `base`.
struct ParameterMap {
  std::vector<double> base;     // full coefficient vector (model order)
  std::vector<int> free_index;  // per coefficient: index in x, or -1 if fixed
  size_t num_free = 0;

  static ParameterMap AllFree(const std::vector<double>& p);
  void Fix(size_t coefficient);
  std::vector<double> ToFree(const std::vector<double>& p) const;
  std::vector<double> ToFull(const double* x) const;
};

// Normal equations of one residual group, over free coefficients.
struct GroupNormalEquations {
  Eigen::MatrixXd jtj;  // J_k^T J_k
  Eigen::VectorXd jtr;  // J_k^T r_k
  double rss = 0.0;     // r_k^T r_k
  size_t rows = 0;
};

class LeastSquaresProblem;

// What the C callbacks reach: the problem, an optional progress callback
// (nonzero return stops the solver) and the last evaluation error. Solvers
// may evaluate from several threads at once (plugin_abi.h), so the error is
// written under a lock.
struct SolveContext {
  const LeastSquaresProblem* problem = nullptr;  // not owned; outlives the solve
  std::function<int(int, double)> on_iteration;
  void SetLastError(const std::string& e) {
    std::lock_guard<std::mutex> lock(mutex);
    last_error = e;
  }
  std::string LastError() const {
    std::lock_guard<std::mutex> lock(mutex);
    return last_error;
  }

 private:
  mutable std::mutex mutex;
  std::string last_error;
};

class LeastSquaresProblem {
 public:
  // temperature: optional; the map is then over the expanded vector.
  LeastSquaresProblem(const Dataset& data, const Model& model, const Objective& objective,
                      std::vector<size_t> stations, ParameterMap map,
                      const TemperatureTerms* temperature = nullptr);

  size_t num_parameters() const { return map_.num_free; }
  size_t num_residuals() const { return num_residuals_; }
  const ParameterMap& map() const { return map_; }
  const std::vector<size_t>& stations() const { return stations_; }
  const Objective& objective() const { return objective_; }

  // Residuals, group-major: group k occupies rows [offset(k), offset(k+1)).
  void Residuals(const double* x, double* r) const;
  // Dense row-major Jacobian (num_residuals x num_parameters); r may be null.
  void Jacobian(const double* x, double* r, double* jac) const;
  // Residuals and dense Jacobian of stations [first, first + count) of the
  // fit list (group-major within the block); r or jac may be null.
  void StationBlock(const double* x, size_t first, size_t count, double* r, double* jac) const;
  size_t residuals_per_station() const;
  // Per-group normal equations, accumulated without storing J: summed over
  // fixed chunks of stations, each on whichever of `threads` threads is
  // free, then the chunks in order, so the sums do not depend on threads.
  // The last result is kept: a solver's final evaluation is at the x the
  // fit then assesses.
  std::vector<GroupNormalEquations> NormalEquationsByGroup(const double* x) const;
  void set_threads(int threads) { threads_ = threads; }
  size_t GroupOffset(size_t group) const { return group_offset_[group]; }

  // The C view for solver plugins; ctx must outlive the solve.
  incal_problem CProblem(struct SolveContext* ctx) const;

 private:
  // Runs `body(group, first, n, r, jac)` over batches; jac in compact columns.
  // Over stations [begin, end) of the fit list (end 0: all).
  template <class Body>
  void ForEachBatch(const double* x, bool with_jacobian, Body body, size_t begin = 0, size_t end = 0) const;

  // Referenced, not owned: they outlive the problem (see the top).
  const Dataset& data_;
  const Model& model_;
  const Objective& objective_;
  const TemperatureTerms* temperature_;  // null without temperature terms
  std::vector<size_t> stations_;
  ParameterMap map_;
  size_t num_residuals_ = 0;
  int threads_ = 1;
  size_t model_size_ = 0;  // the model's (expanded) coefficients; the objective's follow
  std::vector<size_t> group_offset_;
  // Per group: the model coefficients its compact Jacobian columns are.
  std::vector<std::vector<size_t>> group_columns_;
  mutable std::mutex last_mutex_;
  mutable std::vector<double> last_x_;
  mutable std::vector<GroupNormalEquations> last_normal_equations_;
};

}  // namespace incal

#endif  // INCAL_LEAST_SQUARES_PROBLEM_H_
