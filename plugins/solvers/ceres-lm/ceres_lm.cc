// ceres-lm: Levenberg-Marquardt (or dogleg) from Ceres Solver on the
// problem exactly as the host delivers it.
//
// Residual blocks of `block_stations` stations (or the whole residual
// vector as one block), with run-time sizes, whose Jacobians are the host's
// (no second differentiation path). Bounds become Ceres parameter bounds. The host's robust loss is
// already folded into the residuals, so Ceres sees a plain least-squares
// problem and reaches the same optimum as the other solvers.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <ceres/ceres.h>

#include "incal/plugin_abi.h"
#include "incal/sdk_options.h"
#include "incal/solver_sdk.h"

namespace {

struct Settings {
  long max_iterations = 100;
  // Tight by default: solvers must agree to 1e-3 sigma, which a relative
  // cost change of 1e-6 (Ceres' default) does not guarantee.
  double function_tolerance = 1e-12;
  double gradient_tolerance = 1e-14;
  double step_tolerance = 1e-10;  // Ceres' parameter_tolerance
  ceres::LinearSolverType linear_solver = ceres::DENSE_NORMAL_CHOLESKY;
  ceres::TrustRegionStrategyType trust_region = ceres::LEVENBERG_MARQUARDT;
  long threads = 1;
  // 0: all residuals in one block; N: one block per N stations. 64 was the
  // fastest layout measured at every size from 100 to 100 000 stations, and
  // it halves memory against one block (benchmarks/RESULTS.md).
  long block_stations = 64;
  bool verbose = false;
};

Settings ReadSettings(const incal::sdk::Options& o) {
  Settings s;
  s.max_iterations = o.GetInt("max_iterations", s.max_iterations, 0, 1000000);
  s.function_tolerance = o.GetDouble("function_tolerance", s.function_tolerance, 0, 1);
  s.gradient_tolerance = o.GetDouble("gradient_tolerance", s.gradient_tolerance, 0, 1);
  s.step_tolerance = o.GetDouble("step_tolerance", s.step_tolerance, 0, 1);
  const std::string ls = o.GetChoice("linear_solver", "dense_normal_cholesky", {"dense_qr", "dense_normal_cholesky"});
  s.linear_solver = ls == "dense_qr" ? ceres::DENSE_QR : ceres::DENSE_NORMAL_CHOLESKY;
  const std::string tr = o.GetChoice("trust_region", "levenberg_marquardt", {"levenberg_marquardt", "dogleg"});
  s.trust_region = tr == "dogleg" ? ceres::DOGLEG : ceres::LEVENBERG_MARQUARDT;
  s.threads = o.GetInt("threads", s.threads, 1, 256);
  s.block_stations = o.GetInt("block_stations", s.block_stations, 0, 100000000);
  s.verbose = o.GetBool("verbose", s.verbose);
  return s;
}

void Validate(const incal::sdk::Options& options) { ReadSettings(options); }

// All residuals as one block; Ceres' Jacobian layout (row-major, one
// parameter block) is exactly the host's.
class HostCost : public ceres::CostFunction {
 public:
  explicit HostCost(const incal_problem& p) : p_(p) {
    set_num_residuals(static_cast<int>(p.num_residuals));
    mutable_parameter_block_sizes()->push_back(static_cast<int>(p.num_parameters));
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    if (jacobians != nullptr && jacobians[0] != nullptr)
      return p_.jacobian(p_.context, parameters[0], residuals, jacobians[0]) == 0;
    return p_.residuals(p_.context, parameters[0], residuals) == 0;
  }

 private:
  const incal_problem& p_;
};

// Stations [first, first + count) as one block.
class StationRangeCost : public ceres::CostFunction {
 public:
  StationRangeCost(const incal_problem& p, size_t first, size_t count) : p_(p), first_(first), count_(count) {
    set_num_residuals(static_cast<int>(count * p.residuals_per_station));
    mutable_parameter_block_sizes()->push_back(static_cast<int>(p.num_parameters));
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    double* j = jacobians != nullptr ? jacobians[0] : nullptr;
    return p_.station_block(p_.context, parameters[0], first_, count_, residuals, j) == 0;
  }

 private:
  const incal_problem& p_;
  size_t first_, count_;
};

class Progress : public ceres::IterationCallback {
 public:
  explicit Progress(const incal_problem& p) : p_(p) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    if (s.iteration == 0 || !s.step_is_successful || p_.on_iteration == nullptr) return ceres::SOLVER_CONTINUE;
    return p_.on_iteration(p_.context, s.iteration, s.cost) != 0 ? ceres::SOLVER_TERMINATE_SUCCESSFULLY
                                                                 : ceres::SOLVER_CONTINUE;
  }

 private:
  const incal_problem& p_;
};

// Residual blocks of block_stations stations (or one block), and the bounds.
void AddResiduals(const incal_problem& problem, const Settings& s, double* x, ceres::Problem* cp) {
  if (s.block_stations == 0 || problem.station_block == nullptr) {
    cp->AddResidualBlock(new HostCost(problem), nullptr, x);
  } else {
    const size_t step = static_cast<size_t>(s.block_stations);
    for (size_t first = 0; first < problem.num_stations; first += step)
      cp->AddResidualBlock(new StationRangeCost(problem, first, std::min(step, problem.num_stations - first)),
                           nullptr, x);
  }
  const int P = static_cast<int>(problem.num_parameters);
  for (int i = 0; i < P; ++i) {
    if (problem.lower && std::isfinite(problem.lower[i])) cp->SetParameterLowerBound(x, i, problem.lower[i]);
    if (problem.upper && std::isfinite(problem.upper[i])) cp->SetParameterUpperBound(x, i, problem.upper[i]);
  }
}

ceres::Solver::Options SolverOptions(const Settings& s) {
  ceres::Solver::Options so;
  so.max_num_iterations = static_cast<int>(s.max_iterations);
  so.function_tolerance = s.function_tolerance;
  so.gradient_tolerance = s.gradient_tolerance;
  so.parameter_tolerance = s.step_tolerance;
  so.linear_solver_type = s.linear_solver;
  so.trust_region_strategy_type = s.trust_region;
  so.num_threads = static_cast<int>(s.threads);
  so.logging_type = s.verbose ? ceres::PER_MINIMIZER_ITERATION : ceres::SILENT;
  so.minimizer_progress_to_stdout = s.verbose;
  return so;
}

// Iterations count successful steps only, as the other solvers do.
void Summarize(const ceres::Solver::Summary& summary, incal_solve_summary* out) {
  out->initial_cost = summary.initial_cost;
  out->final_cost = summary.final_cost;
  out->iterations = 0;
  for (const auto& it : summary.iterations)
    if (it.iteration > 0 && it.step_is_successful) ++out->iterations;
  switch (summary.termination_type) {
    case ceres::CONVERGENCE: out->status = INCAL_SOLVE_CONVERGED; break;
    case ceres::USER_SUCCESS:
    case ceres::NO_CONVERGENCE: out->status = INCAL_SOLVE_NOT_CONVERGED; break;
    default: out->status = INCAL_SOLVE_FAILED; break;
  }
  std::snprintf(out->message, sizeof out->message, "%s: %s", ceres::TerminationTypeToString(summary.termination_type),
                summary.message.c_str());
}

void Solve(const incal_problem& problem, const incal::sdk::Options& options, double* x, incal_solve_summary* out) {
  const Settings s = ReadSettings(options);
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem cp(po);
  AddResiduals(problem, s, x, &cp);
  ceres::Solver::Options so = SolverOptions(s);
  Progress progress(problem);
  so.callbacks.push_back(&progress);
  ceres::Solver::Summary summary;
  ceres::Solve(so, &cp, &summary);
  Summarize(summary, out);
}

const char* const kOptionNames[] = {"max_iterations", "function_tolerance", "gradient_tolerance",
                                    "step_tolerance", "linear_solver", "trust_region",
                                    "threads", "block_stations", "verbose", nullptr};

// Earlier names, still accepted with a warning (one name per notion across solvers).
const char* const kRenamedOptions[] = {"parameter_tolerance", "step_tolerance", nullptr};

}  // namespace

INCAL_SOLVER_PLUGIN_WITH("ceres-lm",
                    "Ceres Solver trust region (Levenberg-Marquardt or dogleg) on the host's dense Jacobian, with bounds",
                    kOptionNames,
      "max_iterations: whole number (default 100)\n"
      "function_tolerance: relative cost change (default 1e-12)\n"
      "gradient_tolerance: Ceres' projected-gradient test (default 1e-14)\n"
      "step_tolerance: relative step, Ceres' parameter_tolerance (default 1e-10)\n"
      "linear_solver: dense_normal_cholesky | dense_qr (default dense_normal_cholesky)\n"
      "trust_region: levenberg_marquardt | dogleg (default levenberg_marquardt)\n"
      "threads: whole number (default 1)\n"
      "block_stations: 0 = all residuals in one Ceres block, N = one block per N stations (default 64)\n"
      "verbose: true | false (default false; Ceres' per-iteration log)",
                    1, Validate, Solve, INCAL_CONCURRENCY_REENTRANT, kRenamedOptions)
