// The rate triad's time-series residual (docs/gyroscopes.md): over each
// motion between two still intervals, the corrected rates integrated from
// the last still sample of one interval to the first of the next must turn
// the first interval's gravity direction onto the next one's (Tedaldi et
// al. 2014, as imu_tk fits it). Three residuals per motion, the difference
// of unit vectors (about the angle in radians for small errors).
//
// A motion is the problem's "station" for solvers that want blocks. The
// series, model and motions are referenced and must outlive the problem.
// Evaluation is const with its own scratch: safe from several threads.
#ifndef INCAL_PROBLEM_RATE_MOTION_PROBLEM_H_
#define INCAL_PROBLEM_RATE_MOTION_PROBLEM_H_

#include <cstddef>
#include <mutex>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "incal/plugin_abi.h"
#include "plugin_host/model.h"
#include "problem/least_squares_problem.h"

namespace incal {

struct RateMotion {
  size_t first = 0, last = 0;        // samples of the series (last still sample, first still sample)
  Eigen::Vector3d down_from, down_to;  // corrected gravity directions (unit) of the two intervals
};

class RateMotionProblem {
 public:
  // t: n sample times (s); raw_w: 3 n raw rates (bias already taken off
  // when it is not fitted); map over the model's coefficient vector.
  RateMotionProblem(const Model& model, const double* t, const double* raw_w, const std::vector<RateMotion>& motions,
                    ParameterMap map);

  size_t num_parameters() const { return map_.num_free; }
  size_t num_residuals() const { return 3 * motions_.size(); }
  const ParameterMap& map() const { return map_; }

  // Motions [first, first + count): residuals (3 each) and, when jac is not
  // null, their dense row-major Jacobian over the free coefficients.
  void Block(const double* x, size_t first, size_t count, double* r, double* jac) const;
  // Every motion's residuals (3 each), on `threads` threads.
  void Residuals(const double* x, double* r) const;
  // Every motion's residuals and Jacobian (row-major), the motions on
  // `threads` threads (each fills its own rows: the same numbers on any
  // number). The last evaluation is kept: a solver's final one is at the
  // solution the fit then assesses.
  void Evaluate(const double* x, Eigen::VectorXd* r, Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>* jac) const;
  // Normal equations over every motion: cost 1/2 |r|^2.
  void NormalEquations(const double* x, double* cost, Eigen::MatrixXd* jtj, Eigen::VectorXd* jtr) const;
  void set_threads(int threads) { threads_ = threads; }

  // The C view for solver plugins (errors land in ctx, as for the fit's
  // own problem); ctx must outlive the solve.
  incal_problem CProblem(SolveContext* ctx) const;

 private:
  const Model& model_;
  const double* t_;
  const double* raw_w_;
  const std::vector<RateMotion>& motions_;
  ParameterMap map_;
  std::vector<size_t> columns_;  // the model's rate columns
  int threads_ = 1;
  mutable std::mutex last_mutex_;
  mutable std::vector<double> last_x_;
  mutable Eigen::VectorXd last_r_;
  mutable Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> last_jac_;
  // What the C callbacks reach (set by CProblem): the problem and the context.
  mutable std::pair<const RateMotionProblem*, SolveContext*> binding_{nullptr, nullptr};
};

}  // namespace incal

#endif  // INCAL_PROBLEM_RATE_MOTION_PROBLEM_H_
