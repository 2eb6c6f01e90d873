// gauss-newton: the founding method, x <- x - (J^T J)^-1 J^T r.
//
// Works from the normal equations the host accumulates per station (J is
// never stored). Each step solves the column-scaled system D J^T J D with
// LDLT (D = diag(J^T J)^-1/2), which makes the step independent of the
// coefficients' units (counts-per-g scales next to radians) and lets the
// condition check mean something. Step control: the full Gauss-Newton step
// is tried first and halved until the cost does not increase, so a poor
// start cannot make it diverge. Convergence, all scale-free:
//   gradient:  max_i |J_i^T r| / (|J_i| |r|) <= gradient_tolerance
//              (the cosine between each column and the residual)
//   step:      |dz| <= step_tolerance (|z| + step_tolerance), z = D^-1 x
//   cost:      (cost_old - cost_new) <= function_tolerance * cost_old
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "incal/plugin_abi.h"
#include "incal/sdk_options.h"
#include "incal/solver_sdk.h"

namespace {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Relative cost increase treated as no change: rounding in a sum of squares
// over many residuals.
constexpr double kRoundingSlack = 1e-12;

struct Settings {
  long max_iterations = 100;
  double gradient_tolerance = 1e-10;
  double step_tolerance = 1e-10;
  double function_tolerance = 1e-14;
  long max_step_halvings = 30;
  // Reciprocal condition of the scaled system below which it is singular.
  double singular_rcond = 1e-14;
  bool verbose = false;
};

Settings ReadSettings(const incal::sdk::Options& o) {
  Settings s;
  s.max_iterations = o.GetInt("max_iterations", s.max_iterations, 0, 100000);
  s.gradient_tolerance = o.GetDouble("gradient_tolerance", s.gradient_tolerance, 0, 1);
  s.step_tolerance = o.GetDouble("step_tolerance", s.step_tolerance, 0, 1);
  s.function_tolerance = o.GetDouble("function_tolerance", s.function_tolerance, 0, 1);
  s.max_step_halvings = o.GetInt("max_step_halvings", s.max_step_halvings, 0, 100);
  s.singular_rcond = o.GetDouble("singular_rcond", s.singular_rcond, 0, 1);
  s.verbose = o.GetBool("verbose", s.verbose);
  return s;
}

void Validate(const incal::sdk::Options& options) { ReadSettings(options); }

void Finish(incal_solve_summary* s, int status, const std::string& message) {
  s->status = status;
  std::snprintf(s->message, sizeof s->message, "%s", message.c_str());
}

std::string Format(const char* fmt, double a, double b = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, a, b);
  return buf;
}

class GaussNewton {
 public:
  GaussNewton(const incal_problem& p, const Settings& s)
      : p_(p), s_(s), P_(p.num_parameters), A_(P_, P_), b_(P_), r_(p.num_residuals) {}

  void Run(double* x_io, incal_solve_summary* out) {
    Eigen::Map<Eigen::VectorXd> x(x_io, P_);
    out->iterations = 0;
    double cost = 0;
    if (p_.normal_equations(p_.context, x.data(), &cost, A_.data(), b_.data()) != 0 || !std::isfinite(cost))
      return Finish(out, INCAL_SOLVE_FAILED, "the residuals cannot be evaluated at the initial guess");
    out->initial_cost = out->final_cost = cost;
    for (int it = 0;; ++it) {
      if (cost == 0.0) return Finish(out, INCAL_SOLVE_CONVERGED, "converged: zero residual");
      Eigen::VectorXd d, dz;
      std::string failure;
      if (!ColumnScale(&d, &failure)) return Finish(out, INCAL_SOLVE_FAILED, failure);
      const double grad_cos = (d.cwiseProduct(b_)).cwiseAbs().maxCoeff() / std::sqrt(2.0 * cost);
      if (grad_cos <= s_.gradient_tolerance)
        return Finish(out, INCAL_SOLVE_CONVERGED,
                      Format("converged: gradient cosine %.3g <= %.3g", grad_cos, s_.gradient_tolerance));
      if (it >= s_.max_iterations)
        return Finish(out, INCAL_SOLVE_NOT_CONVERGED,
                      "not converged: reached max_iterations = " + std::to_string(s_.max_iterations));
      if (!ScaledStep(d, &dz, &failure)) return Finish(out, INCAL_SOLVE_FAILED, failure);
      const Eigen::VectorXd dx = d.cwiseProduct(dz);
      const double z_norm = x.cwiseQuotient(d).norm();
      double t = 1.0, new_cost = 0;
      Eigen::VectorXd x_new(P_);
      const StepOutcome step = Backtrack(x, dx, cost, &t, &new_cost, &x_new);
      if (step == StepOutcome::kJacobianFailed)
        return Finish(out, INCAL_SOLVE_FAILED, "the Jacobian cannot be evaluated at an accepted step");
      const double rel_step = t * dz.norm() / (z_norm + s_.step_tolerance);
      if (step == StepOutcome::kRejected) {
        // Restore the normal equations at x for the caller's consistency.
        p_.normal_equations(p_.context, x.data(), &cost, A_.data(), b_.data());
        if (dz.norm() <= 1e-8 * (z_norm + 1e-8))
          return Finish(out, INCAL_SOLVE_CONVERGED,
                        Format("converged: no further decrease at rounding level (relative step %.3g)",
                               dz.norm() / (z_norm + 1e-300)));
        return Finish(out, INCAL_SOLVE_NOT_CONVERGED, "not converged: the step cannot reduce the cost");
      }
      x = x_new;
      const double decrease = std::max(0.0, cost - new_cost);
      const double old_cost = cost;
      cost = new_cost;
      out->iterations = it + 1;
      out->final_cost = cost;
      if (s_.verbose)
        std::fprintf(stderr, "gauss-newton %3d  cost %.10e  step %.3g  t %.3g\n", it + 1, cost, rel_step, t);
      if (p_.on_iteration && p_.on_iteration(p_.context, it + 1, cost) != 0)
        return Finish(out, INCAL_SOLVE_NOT_CONVERGED, "not converged: stopped by the caller");
      if (rel_step <= s_.step_tolerance)
        return Finish(out, INCAL_SOLVE_CONVERGED,
                      Format("converged: relative step %.3g <= %.3g", rel_step, s_.step_tolerance));
      if (decrease <= s_.function_tolerance * old_cost)
        return Finish(out, INCAL_SOLVE_CONVERGED,
                      Format("converged: relative cost decrease %.3g <= %.3g", decrease / old_cost,
                             s_.function_tolerance));
    }
  }

 private:
  enum class StepOutcome { kAccepted, kRejected, kJacobianFailed };

  // d = diag(J^T J)^-1/2; a column of zeros is a coefficient nothing depends on.
  bool ColumnScale(Eigen::VectorXd* d, std::string* failure) const {
    d->resize(P_);
    for (size_t i = 0; i < P_; ++i) {
      if (!(A_(i, i) > 0)) {
        *failure = "singular: coefficient " + std::to_string(i) + " has no effect on the residuals";
        return false;
      }
      (*d)[i] = 1.0 / std::sqrt(A_(i, i));
    }
    return true;
  }

  // The Gauss-Newton step in scaled coefficients, dz = -(D A D)^-1 D b.
  bool ScaledStep(const Eigen::VectorXd& d, Eigen::VectorXd* dz, std::string* failure) const {
    const Eigen::MatrixXd As = d.asDiagonal() * Eigen::MatrixXd(A_) * d.asDiagonal();
    Eigen::LDLT<Eigen::MatrixXd> ldlt(As);
    if (ldlt.info() != Eigen::Success || !(ldlt.rcond() > s_.singular_rcond)) {
      *failure = Format("singular normal equations (reciprocal condition %.3g of the scaled system): "
                        "the problem is rank-deficient",
                        ldlt.rcond());
      return false;
    }
    *dz = -ldlt.solve(d.cwiseProduct(b_));
    return true;
  }

  // Full step first, halved until the cost does not rise beyond rounding
  // noise (near the optimum the cost is flat to ~1e-15 relative, and
  // rejecting such steps costs a wasted evaluation). On acceptance A_ and b_
  // hold the normal equations at *x_new.
  StepOutcome Backtrack(const Eigen::Map<Eigen::VectorXd>& x, const Eigen::VectorXd& dx, double cost, double* t,
                        double* new_cost, Eigen::VectorXd* x_new) {
    const double acceptable = cost * (1.0 + kRoundingSlack);
    for (long h = 0; h <= s_.max_step_halvings; ++h, *t *= 0.5) {
      *x_new = x + *t * dx;
      if (h == 0) {
        // Most steps are accepted: evaluate the next normal equations now.
        if (p_.normal_equations(p_.context, x_new->data(), new_cost, A_.data(), b_.data()) == 0 &&
            std::isfinite(*new_cost) && *new_cost <= acceptable)
          return StepOutcome::kAccepted;
        continue;
      }
      if (p_.residuals(p_.context, x_new->data(), r_.data()) != 0) continue;
      *new_cost = 0.5 * r_.squaredNorm();
      if (std::isfinite(*new_cost) && *new_cost <= acceptable) {
        if (p_.normal_equations(p_.context, x_new->data(), new_cost, A_.data(), b_.data()) != 0)
          return StepOutcome::kJacobianFailed;
        return StepOutcome::kAccepted;
      }
    }
    return StepOutcome::kRejected;
  }

  const incal_problem& p_;
  Settings s_;
  size_t P_;
  RowMatrix A_;
  Eigen::VectorXd b_;
  Eigen::VectorXd r_;
};

void Solve(const incal_problem& problem, const incal::sdk::Options& options, double* x, incal_solve_summary* summary) {
  const Settings s = ReadSettings(options);
  if (problem.lower != nullptr || problem.upper != nullptr)
    throw std::invalid_argument("gauss-newton does not support bounds; use ceres-lm or ipopt");
  GaussNewton(problem, s).Run(x, summary);
}

const char* const kOptionNames[] = {"max_iterations",    "gradient_tolerance", "step_tolerance",
                                    "function_tolerance", "max_step_halvings",  "singular_rcond",
                                    "verbose",            nullptr};

}  // namespace

INCAL_SOLVER_PLUGIN("gauss-newton",
                    "the founding method: Gauss-Newton on column-scaled normal equations (LDLT) with step halving",
                    kOptionNames,
      "max_iterations: whole number (default 100)\n"
      "gradient_tolerance: largest cosine between a Jacobian column and the residual (default 1e-10)\n"
      "step_tolerance: relative step in scaled coefficients (default 1e-10)\n"
      "function_tolerance: relative cost decrease (default 1e-14)\n"
      "max_step_halvings: whole number (default 30)\n"
      "singular_rcond: reciprocal condition of the scaled system treated as singular (default 1e-14)\n"
      "verbose: true | false (default false)",
                    0, Validate, Solve)
