#include "problem/rate_motion_problem.h"

#include <algorithm>
#include <exception>

#include "base/parallel_for.h"
#include "geometry/rate_integration.h"

namespace incal {
namespace {
constexpr size_t sdk_max_columns = 64;  // a triad's columns at most (model_sdk.h)
using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
}  // namespace

RateMotionProblem::RateMotionProblem(const Model& model, const double* t, const double* raw_w,
                                     const std::vector<RateMotion>& motions, ParameterMap map)
    : model_(model), t_(t), raw_w_(raw_w), motions_(motions), map_(std::move(map)),
      columns_(model.columns(INCAL_TRIAD_RATE)) {}

void RateMotionProblem::Block(const double* x, size_t first, size_t count, double* r, double* jac) const {
  const std::vector<double> p = map_.ToFull(x);
  const size_t P = map_.num_free, C = columns_.size();
  // Scratch kept per thread: a motion's Jacobian is over 100 kB, which
  // malloc would map and unmap (page faults) on every evaluation.
  thread_local std::vector<double> w, jw, dv;
  if (jac) std::fill(jac, jac + 3 * count * P, 0.0);
  for (size_t m = 0; m < count; ++m) {
    const RateMotion& mo = motions_[first + m];
    const size_t n = mo.last - mo.first + 1;
    w.resize(3 * n);
    if (jac) jw.resize(3 * n * C);
    incal_model_eval req = RateEvalRequest(n, raw_w_ + 3 * mo.first, w.data(), jac ? jw.data() : nullptr);
    req.params = p.data();
    model_.Evaluate(req);
    // The integrator indexes samples from the series' start: shift both.
    const Eigen::Vector3d v = TurnedVector(t_ + mo.first, w.data(), 0, n - 1, mo.down_from, jac ? &dv : nullptr);
    const Eigen::Vector3d res = mo.down_to - v;
    if (r) r[3 * m] = res[0], r[3 * m + 1] = res[1], r[3 * m + 2] = res[2];
    if (!jac) continue;
    // d r / d theta = -sum_s (d v / d w_s) (d w_s / d theta), in plain
    // loops: C is the model's, and per sample the products are tiny.
    double J[3 * sdk_max_columns] = {};
    for (size_t s = 0; s < n; ++s) {
      const double* a = &dv[9 * s];
      const double* b = &jw[3 * s * C];
      for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k) {
          const double aik = a[3 * i + k];
          const double* bk = b + k * C;
          double* Ji = J + i * C;
          for (size_t c = 0; c < C; ++c) Ji[c] -= aik * bk[c];
        }
    }
    for (size_t c = 0; c < C; ++c) {
      const int f = map_.free_index[columns_[c]];
      if (f < 0) continue;
      for (int i = 0; i < 3; ++i) jac[(3 * m + i) * P + f] = J[i * C + c];
    }
  }
}

void RateMotionProblem::Residuals(const double* x, double* r) const {
  ParallelFor(threads_, motions_.size(), [&](size_t k, int) { Block(x, k, 1, r + 3 * k, nullptr); });
}

void RateMotionProblem::Evaluate(const double* x, Eigen::VectorXd* r, RowMatrix* jac) const {
  const size_t P = map_.num_free, M = motions_.size();
  {
    std::lock_guard<std::mutex> lock(last_mutex_);
    if (last_x_.size() == P && std::equal(last_x_.begin(), last_x_.end(), x)) {
      *r = last_r_, *jac = last_jac_;
      return;
    }
  }
  r->resize(3 * M);
  jac->resize(3 * M, P);
  ParallelFor(threads_, M, [&](size_t k, int) { Block(x, k, 1, r->data() + 3 * k, jac->data() + 3 * k * P); });
  std::lock_guard<std::mutex> lock(last_mutex_);
  last_x_.assign(x, x + P), last_r_ = *r, last_jac_ = *jac;
}

void RateMotionProblem::NormalEquations(const double* x, double* cost, Eigen::MatrixXd* jtj,
                                        Eigen::VectorXd* jtr) const {
  Eigen::VectorXd r;
  RowMatrix J;
  Evaluate(x, &r, &J);
  *cost = 0.5 * r.squaredNorm();
  *jtj = J.transpose() * J;
  *jtr = J.transpose() * r;
}

namespace {
template <class F>
int Guarded(void* c, F f) {
  auto* b = static_cast<const std::pair<const RateMotionProblem*, SolveContext*>*>(c);
  try {
    f(*b->first);
    return 0;
  } catch (const std::exception& e) {
    b->second->SetLastError(e.what());
    return 1;
  }
}
}  // namespace

incal_problem RateMotionProblem::CProblem(SolveContext* ctx) const {
  binding_ = {this, ctx};
  incal_problem p{};
  p.context = &binding_;
  p.num_parameters = map_.num_free;
  p.num_residuals = num_residuals();
  p.residuals = [](void* c, const double* x, double* r) {
    return Guarded(c, [&](const RateMotionProblem& self) { self.Residuals(x, r); });
  };
  p.jacobian = [](void* c, const double* x, double* r, double* j) {
    return Guarded(c, [&](const RateMotionProblem& self) { self.Block(x, 0, self.motions_.size(), r, j); });
  };
  p.normal_equations = [](void* c, const double* x, double* cost, double* jtj, double* jtr) {
    return Guarded(c, [&](const RateMotionProblem& self) {
      Eigen::MatrixXd A;
      Eigen::VectorXd b;
      self.NormalEquations(x, cost, &A, &b);
      const size_t P = self.num_parameters();
      Eigen::Map<RowMatrix>(jtj, P, P) = A;
      Eigen::Map<Eigen::VectorXd>(jtr, P) = b;
    });
  };
  p.num_stations = motions_.size();
  p.residuals_per_station = 3;
  p.station_block = [](void* c, const double* x, size_t first, size_t count, double* r, double* j) {
    return Guarded(c, [&](const RateMotionProblem& self) { self.Block(x, first, count, r, j); });
  };
  p.on_iteration = [](void* c, int iteration, double cost) {
    SolveContext* ctx = static_cast<const std::pair<const RateMotionProblem*, SolveContext*>*>(c)->second;
    return ctx->on_iteration ? ctx->on_iteration(iteration, cost) : 0;
  };
  return p;
}

}  // namespace incal
