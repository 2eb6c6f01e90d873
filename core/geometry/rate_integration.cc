#include "geometry/rate_integration.h"

#include <cmath>

namespace incal {
namespace {

// dq/dt = q (x) (0, w) / 2, as a 4-vector (w, x, y, z).
Eigen::Vector4d Derivative(const Eigen::Vector4d& q, const Eigen::Vector3d& w) {
  const double a = q[0];
  const Eigen::Vector3d v = q.tail<3>();
  Eigen::Vector4d d;
  d[0] = -0.5 * v.dot(w);
  d.tail<3>() = 0.5 * (a * w + v.cross(w));
  return d;
}

Eigen::Vector4d AsVector(const Eigen::Quaterniond& q) { return {q.w(), q.x(), q.y(), q.z()}; }

// The rate midway between samples i and i + 1 is sum_j weight_j w_j over
// samples first_j .. first_j + count - 1: the cubic through the four samples
// nearest that step within [first, last] (Lagrange on their times), or the
// mean of the two when the motion has fewer than four samples.
struct Midpoint {
  size_t first = 0, count = 0;
  double weight[4] = {0, 0, 0, 0};
};
Midpoint MidpointWeights(const double* t, size_t first, size_t last, size_t i) {
  Midpoint m;
  if (last - first < 3) {
    m.first = i, m.count = 2, m.weight[0] = m.weight[1] = 0.5;
    return m;
  }
  m.first = i > first ? i - 1 : first;
  if (m.first + 3 > last) m.first = last - 3;
  m.count = 4;
  const double tm = 0.5 * (t[i] + t[i + 1]);
  for (size_t j = 0; j < 4; ++j) {
    double num = 1.0, den = 1.0;  // one division per weight: this runs for every step of every evaluation
    for (size_t k = 0; k < 4; ++k)
      if (k != j) num *= tm - t[m.first + k], den *= t[m.first + j] - t[m.first + k];
    m.weight[j] = num / den;
  }
  return m;
}

Eigen::Vector3d MidpointRate(const Midpoint& m, const double* w) {
  Eigen::Vector3d out = Eigen::Vector3d::Zero();
  for (size_t j = 0; j < m.count; ++j) out += m.weight[j] * Eigen::Map<const Eigen::Vector3d>(w + 3 * (m.first + j));
  return out;
}

// Derivative(y, w) = F(w) y = B(y) w.
Eigen::Matrix4d RateMatrix(const Eigen::Vector3d& w) {
  Eigen::Matrix4d f;
  f << 0, -w.x(), -w.y(), -w.z(),  //
      w.x(), 0, w.z(), -w.y(),     //
      w.y(), -w.z(), 0, w.x(),     //
      w.z(), w.y(), -w.x(), 0;
  return 0.5 * f;
}
Eigen::Matrix<double, 4, 3> StateMatrix(const Eigen::Vector4d& y) {
  const double a = y[0];
  const Eigen::Vector3d v = y.tail<3>();
  Eigen::Matrix<double, 4, 3> b;
  b.row(0) = -v.transpose();
  b.bottomRows<3>() << a, -v.z(), v.y(),  //
      v.z(), a, -v.x(),                  //
      -v.y(), v.x(), a;
  return 0.5 * b;
}

// One step in reverse: given lam = d out / d (the step's end, renormalised),
// returns d out / d (its start) and adds d out / d w0, wm, w1 to g0, gm,
// g1. Each stage is bilinear in (y, w), d f = F(w) dy + B(y) dw, so the
// adjoint runs back through the four stages at the cost of about two
// forward steps (3 output rows, not the 13 columns of a forward tangent).
Eigen::Matrix<double, 3, 4> StepAdjoint(const Eigen::Vector4d& y, const Eigen::Vector3d& w0, const Eigen::Vector3d& wm,
                                        const Eigen::Vector3d& w1, double h, const Eigen::Matrix<double, 3, 4>& lam,
                                        Eigen::Matrix3d* g0, Eigen::Matrix3d* gm, Eigen::Matrix3d* g1) {
  using Adj = Eigen::Matrix<double, 3, 4>;
  const Eigen::Matrix4d F0 = RateMatrix(w0), Fm = RateMatrix(wm), F1 = RateMatrix(w1);
  const Eigen::Vector4d k1 = F0 * y, s2 = y + 0.5 * h * k1, k2 = Fm * s2, s3 = y + 0.5 * h * k2, k3 = Fm * s3,
                        s4 = y + h * k3, k4 = F1 * s4;
  const Eigen::Vector4d next = y + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  const double norm = next.norm();
  const Eigen::Vector4d n = next / norm;
  const Adj lam_next = (lam - (lam * n) * n.transpose()) / norm;
  Adj lam_y = lam_next, lam_k1 = lam_next * (h / 6.0), lam_k2 = lam_next * (h / 3.0),
      lam_k3 = lam_next * (h / 3.0);
  const Adj lam_k4 = lam_next * (h / 6.0);
  *g1 += lam_k4 * StateMatrix(s4);
  const Adj lam_s4 = lam_k4 * F1;
  lam_y += lam_s4, lam_k3 += h * lam_s4;
  *gm += lam_k3 * StateMatrix(s3);
  const Adj lam_s3 = lam_k3 * Fm;
  lam_y += lam_s3, lam_k2 += 0.5 * h * lam_s3;
  *gm += lam_k2 * StateMatrix(s2);
  const Adj lam_s2 = lam_k2 * Fm;
  lam_y += lam_s2, lam_k1 += 0.5 * h * lam_s2;
  *g0 += lam_k1 * StateMatrix(y);
  lam_y += lam_k1 * F0;
  return lam_y;
}

// d (q* v q) / d q for a unit q = (a, u): q* v q = v - 2a (u x v) + 2 u x (u x v).
Eigen::Matrix<double, 3, 4> TurnJacobian(const Eigen::Vector4d& q, const Eigen::Vector3d& v) {
  const double a = q[0];
  const Eigen::Vector3d u = q.tail<3>();
  Eigen::Matrix3d vx;
  vx << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  Eigen::Matrix<double, 3, 4> d;
  d.col(0) = -2.0 * u.cross(v);
  d.rightCols<3>() = 2.0 * a * vx + 2.0 * (u.dot(v) * Eigen::Matrix3d::Identity() + u * v.transpose() -
                                           2.0 * v * u.transpose());
  return d;
}

}  // namespace

namespace {
// Derivative() in scalars: the forward pass runs it four times a sample,
// and the cost evaluations of a fit are mostly this.
inline void ScalarDerivative(const double* y, const double* w, double* d) {
  d[0] = -0.5 * (y[1] * w[0] + y[2] * w[1] + y[3] * w[2]);
  d[1] = 0.5 * (y[0] * w[0] + y[2] * w[2] - y[3] * w[1]);
  d[2] = 0.5 * (y[0] * w[1] + y[3] * w[0] - y[1] * w[2]);
  d[3] = 0.5 * (y[0] * w[2] + y[1] * w[1] - y[2] * w[0]);
}
}  // namespace

Eigen::Quaterniond RateStep(const Eigen::Quaterniond& q, const Eigen::Vector3d& w0, const Eigen::Vector3d& wm,
                            const Eigen::Vector3d& w1, double dt) {
  const double y[4] = {q.w(), q.x(), q.y(), q.z()};
  double k1[4], k2[4], k3[4], k4[4], s[4];
  ScalarDerivative(y, w0.data(), k1);
  for (int i = 0; i < 4; ++i) s[i] = y[i] + 0.5 * dt * k1[i];
  ScalarDerivative(s, wm.data(), k2);
  for (int i = 0; i < 4; ++i) s[i] = y[i] + 0.5 * dt * k2[i];
  ScalarDerivative(s, wm.data(), k3);
  for (int i = 0; i < 4; ++i) s[i] = y[i] + dt * k3[i];
  ScalarDerivative(s, w1.data(), k4);
  double n[4], norm2 = 0;
  for (int i = 0; i < 4; ++i) {
    n[i] = y[i] + dt / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    norm2 += n[i] * n[i];
  }
  const double inv = 1.0 / std::sqrt(norm2);
  return Eigen::Quaterniond(n[0] * inv, n[1] * inv, n[2] * inv, n[3] * inv);
}

namespace {

// The steps first..last, with each step's start attitude and midpoint rate
// kept when `states` and `mids` are given (the reverse pass needs them).
Eigen::Quaterniond Integrate(const double* t, const double* w, size_t first, size_t last,
                             std::vector<Eigen::Vector4d>* states, std::vector<Eigen::Vector3d>* mids,
                             std::vector<Midpoint>* weights = nullptr) {
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  if (states) states->reserve(last - first), mids->reserve(last - first), weights->reserve(last - first);
  for (size_t i = first; i < last; ++i) {
    const Midpoint m = MidpointWeights(t, first, last, i);
    const Eigen::Vector3d wm = MidpointRate(m, w);
    if (states) states->push_back(AsVector(q)), mids->push_back(wm), weights->push_back(m);
    q = RateStep(q, Eigen::Map<const Eigen::Vector3d>(w + 3 * i), wm, Eigen::Map<const Eigen::Vector3d>(w + 3 * (i + 1)),
                 t[i + 1] - t[i]);
  }
  return q;
}

}  // namespace

Eigen::Vector3d TurnedVector(const double* t, const double* w, size_t first, size_t last, const Eigen::Vector3d& v0,
                             std::vector<double>* jacobian) {
  thread_local std::vector<Eigen::Vector4d> states;  // reused: a fit calls this for every motion, every step
  thread_local std::vector<Eigen::Vector3d> mids;
  thread_local std::vector<Midpoint> weights;
  states.clear(), mids.clear(), weights.clear();
  const Eigen::Quaterniond q = Integrate(t, w, first, last, jacobian ? &states : nullptr, &mids, &weights);
  const Eigen::Vector3d out = q.conjugate() * v0;
  if (!jacobian) return out;
  jacobian->assign(9 * (last - first + 1), 0.0);
  auto add = [&](size_t sample, const Eigen::Matrix3d& d) {  // d out / d w_sample
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) (*jacobian)[9 * (sample - first) + 3 * r + c] += d(r, c);
  };
  Eigen::Matrix<double, 3, 4> adjoint = TurnJacobian(AsVector(q), v0);  // d out / d q_k, from k = last down
  for (size_t i = last; i-- > first;) {
    Eigen::Matrix3d g0 = Eigen::Matrix3d::Zero(), gm = Eigen::Matrix3d::Zero(), g1 = Eigen::Matrix3d::Zero();
    adjoint = StepAdjoint(states[i - first], Eigen::Map<const Eigen::Vector3d>(w + 3 * i), mids[i - first],
                          Eigen::Map<const Eigen::Vector3d>(w + 3 * (i + 1)), t[i + 1] - t[i], adjoint, &g0, &gm, &g1);
    add(i, g0);
    add(i + 1, g1);
    const Midpoint& m = weights[i - first];
    for (size_t j = 0; j < m.count; ++j) add(m.first + j, m.weight[j] * gm);
  }
  return out;
}

Eigen::Quaterniond IntegrateRates(const double* t, const double* w, size_t first, size_t last) {
  return Integrate(t, w, first, last, nullptr, nullptr);
}

}  // namespace incal
