// ipopt: Ipopt's interior-point method on 1/2 |r|^2 with the exact
// gradient J^T r and the Gauss-Newton Hessian J^T J (lower triangle), or
// Ipopt's limited-memory quasi-Newton Hessian instead. r and the normal
// equations are computed once per new x and cached. Variables are scaled by
// the column norms of J at the start, so coefficients in counts-per-g and
// radians converge alike.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>

#include "incal/plugin_abi.h"
#include "incal/sdk_options.h"
#include "incal/solver_sdk.h"

namespace {

using Ipopt::Index;
using Ipopt::Number;

// Options passed through to Ipopt by type; Ipopt validates the values.
const char* const kNumeric[] = {"tol", "acceptable_tol", "max_cpu_time", nullptr};
const char* const kInteger[] = {"max_iter", "print_level", nullptr};  // Ipopt's names
const char* const kString[] = {"mu_strategy", "linear_solver", "hessian_approximation", nullptr};

bool In(const char* const* list, const std::string& key) {
  for (; *list; ++list)
    if (key == *list) return true;
  return false;
}

class HostNlp : public Ipopt::TNLP {
 public:
  HostNlp(const incal_problem& p, double* x, bool exact_hessian)
      : p_(p), x_(x), exact_(exact_hessian), P_(p.num_parameters), jtj_(P_ * P_), jtr_(P_), last_(P_) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag, IndexStyleEnum& style) override {
    n = static_cast<Index>(P_);
    m = 0;
    nnz_jac_g = 0;
    nnz_h_lag = exact_ ? static_cast<Index>(P_ * (P_ + 1) / 2) : 0;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* xl, Number* xu, Index, Number*, Number*) override {
    for (Index i = 0; i < n; ++i) {
      xl[i] = p_.lower && std::isfinite(p_.lower[i]) ? p_.lower[i] : -2e19;
      xu[i] = p_.upper && std::isfinite(p_.upper[i]) ? p_.upper[i] : 2e19;
    }
    return true;
  }
  bool get_starting_point(Index n, bool init_x, Number* x, bool, Number*, Number*, Index, bool, Number*) override {
    if (init_x) std::memcpy(x, x_, sizeof(double) * n);
    return true;
  }
  bool get_scaling_parameters(Number& obj_scaling, bool& use_x_scaling, Index n, Number* x_scaling, bool& use_g_scaling,
                              Index, Number*) override {
    obj_scaling = 1.0;
    use_x_scaling = Update(x_, true);
    for (Index i = 0; use_x_scaling && i < n; ++i) {
      const double a = jtj_[i * P_ + i];
      x_scaling[i] = a > 0 ? std::sqrt(a) : 1.0;
    }
    use_g_scaling = false;
    return true;
  }
  bool eval_f(Index, const Number* x, bool new_x, Number& f) override {
    if (!Update(x, new_x)) return false;
    f = cost_;
    return true;
  }
  bool eval_grad_f(Index n, const Number* x, bool new_x, Number* g) override {
    if (!Update(x, new_x)) return false;
    std::memcpy(g, jtr_.data(), sizeof(double) * n);
    return true;
  }
  bool eval_g(Index, const Number*, bool, Index, Number*) override { return true; }
  bool eval_jac_g(Index, const Number*, bool, Index, Index, Index*, Index*, Number*) override { return true; }
  bool eval_h(Index n, const Number* x, bool new_x, Number obj_factor, Index, const Number*, bool, Index, Index* row,
              Index* col, Number* values) override {
    Index k = 0;
    if (values == nullptr) {
      for (Index i = 0; i < n; ++i)
        for (Index j = 0; j <= i; ++j) row[k] = i, col[k++] = j;
      return true;
    }
    if (!Update(x, new_x)) return false;
    for (Index i = 0; i < n; ++i)
      for (Index j = 0; j <= i; ++j) values[k++] = obj_factor * jtj_[i * P_ + j];
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*, const Number*, Index,
                         const Number*, const Number*, Number obj, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    std::memcpy(x_, x, sizeof(double) * n);
    final_cost_ = obj;
  }
  bool intermediate_callback(Ipopt::AlgorithmMode, Index iter, Number obj, Number, Number, Number, Number, Number,
                             Number, Number, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    if (iter == 0) initial_cost_ = obj;
    iterations_ = iter;
    if (iter > 0 && p_.on_iteration && p_.on_iteration(p_.context, iter, obj) != 0) return false;
    return true;
  }

  double initial_cost_ = NAN, final_cost_ = NAN;
  int iterations_ = 0;

 private:
  // Normal equations at x, once per new point.
  bool Update(const Number* x, bool new_x) {
    // Ipopt's new_x is conservative (it is set on the first evaluation after
    // the scaling pass); the bitwise comparison decides.
    (void)new_x;
    if (valid_ && std::memcmp(x, last_.data(), sizeof(double) * P_) == 0) return true;
    valid_ = p_.normal_equations(p_.context, x, &cost_, jtj_.data(), jtr_.data()) == 0 && std::isfinite(cost_);
    std::memcpy(last_.data(), x, sizeof(double) * P_);
    return valid_;
  }

  const incal_problem& p_;
  double* x_;
  bool exact_;
  size_t P_;
  std::vector<double> jtj_, jtr_, last_;
  double cost_ = 0;
  bool valid_ = false;
};

// Applies options to an Ipopt application; OptionError naming the key.
// max_iterations is Ipopt's max_iter under the name every solver uses.
void ApplyOptions(Ipopt::IpoptApplication& app, const incal::sdk::Options& o, bool* exact_hessian) {
  const bool verbose = o.GetBool("verbose", false);
  app.Options()->SetIntegerValue("print_level", verbose ? 5 : 0);
  app.Options()->SetStringValue("sb", "yes");  // no banner
  app.Options()->SetNumericValue("tol", 1e-8);
  app.Options()->SetIntegerValue("max_iter", 100);
  app.Options()->SetStringValue("nlp_scaling_method", "user-scaling");
  *exact_hessian = true;
  for (const auto& [key, value] : o.InOrder()) {
    if (key == "verbose") continue;
    const std::string ipopt_key = key == "max_iterations" ? "max_iter" : key;
    bool ok = false;
    if (In(kNumeric, ipopt_key)) {
      char* end = nullptr;
      const double v = std::strtod(value.c_str(), &end);
      if (end == value.c_str() || *end) throw incal::sdk::OptionError(key + ": expected a number; got '" + value + "'");
      ok = app.Options()->SetNumericValue(ipopt_key, v);
    } else if (In(kInteger, ipopt_key)) {
      char* end = nullptr;
      const long v = std::strtol(value.c_str(), &end, 10);
      if (end == value.c_str() || *end)
        throw incal::sdk::OptionError(key + ": expected a whole number; got '" + value + "'");
      ok = app.Options()->SetIntegerValue(ipopt_key, static_cast<Index>(v));
    } else {
      ok = app.Options()->SetStringValue(ipopt_key, value);
      if (ok && ipopt_key == "hessian_approximation") *exact_hessian = value == "exact";
    }
    if (!ok)
      throw incal::sdk::OptionError(key + ": Ipopt refused the value '" + value + "' (see Ipopt's options reference)");
  }
}

const char* StatusName(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    case Ipopt::Insufficient_Memory: return "Insufficient_Memory";
    default: return "Internal_Error";
  }
}

void Validate(const incal::sdk::Options& options) {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  bool exact = true;
  ApplyOptions(*app, options, &exact);
}

// Creating and initialising an IpoptApplication registers hundreds of
// options (about 1 ms); quiet solves reuse one for the process, with its
// options cleared and set afresh each time. One, not one per thread: the
// plugin is serial (MUMPS is not thread-safe), and a per-thread one would be
// destroyed at thread exit, outside the host's lock, freeing MUMPS state
// concurrently (a double free under AddressSanitizer). A verbose solve gets its own, because
// the console journal's level is fixed when an application is initialised.
Ipopt::SmartPtr<Ipopt::IpoptApplication> NewApplication() {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  // Initialize(std::istream) reads options from the stream only, never an
  // ipopt.opt file from the working directory.
  std::istringstream no_file("");
  if (app->Initialize(no_file) != Ipopt::Solve_Succeeded) return nullptr;
  return app;
}

Ipopt::SmartPtr<Ipopt::IpoptApplication> ApplicationFor(bool verbose) {
  if (verbose) {
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
    app->Options()->SetIntegerValue("print_level", 5);
    std::istringstream no_file("");
    if (app->Initialize(no_file) != Ipopt::Solve_Succeeded) return nullptr;
    return app;
  }
  static Ipopt::SmartPtr<Ipopt::IpoptApplication> cached = NewApplication();
  if (IsValid(cached)) cached->Options()->clear();
  return cached;
}

void Summarize(Ipopt::ApplicationReturnStatus status, const HostNlp& nlp, incal_solve_summary* out) {
  out->iterations = nlp.iterations_;
  out->initial_cost = nlp.initial_cost_;
  out->final_cost = nlp.final_cost_;
  switch (status) {
    case Ipopt::Solve_Succeeded:
    case Ipopt::Solved_To_Acceptable_Level: out->status = INCAL_SOLVE_CONVERGED; break;
    case Ipopt::Maximum_Iterations_Exceeded:
    case Ipopt::Maximum_CpuTime_Exceeded:
    case Ipopt::User_Requested_Stop: out->status = INCAL_SOLVE_NOT_CONVERGED; break;
    default: out->status = INCAL_SOLVE_FAILED; break;
  }
  std::snprintf(out->message, sizeof out->message, "Ipopt: %s after %d iterations", StatusName(status),
                out->iterations);
}

void Solve(const incal_problem& problem, const incal::sdk::Options& options, double* x, incal_solve_summary* out) {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = ApplicationFor(options.GetBool("verbose", false));
  if (IsNull(app)) throw std::runtime_error("Ipopt failed to initialise");
  bool exact = true;
  ApplyOptions(*app, options, &exact);
  Ipopt::SmartPtr<HostNlp> nlp = new HostNlp(problem, x, exact);
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(nlp)));
  Summarize(status, *nlp, out);
}

const char* const kOptionNames[] = {"tol",         "acceptable_tol", "max_cpu_time",          "max_iterations",
                                    "print_level", "mu_strategy",    "linear_solver",         "hessian_approximation",
                                    "verbose",     nullptr};

// Ipopt's own name, still accepted with a warning (one name per notion across solvers).
const char* const kRenamedOptions[] = {"max_iter", "max_iterations", nullptr};

}  // namespace

// Serial: Ipopt's linear solver in Debian's build is MUMPS, whose
// sequential version keeps global state (concurrent solves crash in
// DMUMPS_LOAD_INIT). The host runs one ipopt solve at a time.
INCAL_SOLVER_PLUGIN_WITH("ipopt",
                    "Ipopt interior point with the Gauss-Newton Hessian J^T J (or limited-memory), with bounds",
                    kOptionNames,
      "tol: Ipopt's convergence tolerance on the column-scaled problem (default 1e-8)\n"
      "max_iterations: whole number, Ipopt's max_iter (default 100)\n"
      "hessian_approximation: exact | limited-memory (default exact = J^T J)\n"
      "mu_strategy: monotone | adaptive (Ipopt's default monotone)\n"
      "linear_solver: Ipopt's linear solver (Debian's build has mumps)\n"
      "acceptable_tol, max_cpu_time: numbers passed to Ipopt\n"
      "print_level: 0..12 (default 0)\n"
      "verbose: true | false (default false; Ipopt's iteration log at print_level 5)",
                    1, Validate, Solve, INCAL_CONCURRENCY_SERIAL, kRenamedOptions)
