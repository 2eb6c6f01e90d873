#include "geometry/rate_integration.h"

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
    double l = 1.0;
    for (size_t k = 0; k < 4; ++k)
      if (k != j) l *= (tm - t[m.first + k]) / (t[m.first + j] - t[m.first + k]);
    m.weight[j] = l;
  }
  return m;
}

Eigen::Vector3d MidpointRate(const double* t, const double* w, size_t first, size_t last, size_t i) {
  const Midpoint m = MidpointWeights(t, first, last, i);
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

// The step's Jacobian: by its start q (4 x 4) and by w0, wm, w1 (4 x 9),
// the renormalisation included. Each stage is bilinear in (y, w), so
// d f = F(w) dy + B(y) dw, carried through the four stages.
void StepJacobian(const Eigen::Vector4d& y, const Eigen::Vector3d& w0, const Eigen::Vector3d& wm,
                  const Eigen::Vector3d& w1, double h, Eigen::Matrix<double, 4, 13>* jac) {
  using J = Eigen::Matrix<double, 4, 13>;
  J jy = J::Zero();
  jy.leftCols<4>().setIdentity();
  auto stage = [&](const Eigen::Vector4d& x, const J& jx, const Eigen::Vector3d& w, int column, Eigen::Vector4d* k,
                   J* jk) {
    *k = RateMatrix(w) * x;
    *jk = RateMatrix(w) * jx;
    jk->middleCols<3>(column) += StateMatrix(x);
  };
  Eigen::Vector4d k1, k2, k3, k4;
  J j1, j2, j3, j4;
  stage(y, jy, w0, 4, &k1, &j1);
  stage(y + 0.5 * h * k1, jy + 0.5 * h * j1, wm, 7, &k2, &j2);
  stage(y + 0.5 * h * k2, jy + 0.5 * h * j2, wm, 7, &k3, &j3);
  stage(y + h * k3, jy + h * j3, w1, 10, &k4, &j4);
  const Eigen::Vector4d next = y + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  const J jnext = jy + h / 6.0 * (j1 + 2 * j2 + 2 * j3 + j4);
  const double norm = next.norm();
  const Eigen::Vector4d n = next / norm;
  *jac = (Eigen::Matrix4d::Identity() - n * n.transpose()) / norm * jnext;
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

Eigen::Quaterniond RateStep(const Eigen::Quaterniond& q, const Eigen::Vector3d& w0, const Eigen::Vector3d& wm,
                            const Eigen::Vector3d& w1, double dt) {
  const Eigen::Vector4d y = AsVector(q);
  const Eigen::Vector4d k1 = Derivative(y, w0);
  const Eigen::Vector4d k2 = Derivative(y + 0.5 * dt * k1, wm);
  const Eigen::Vector4d k3 = Derivative(y + 0.5 * dt * k2, wm);
  const Eigen::Vector4d k4 = Derivative(y + dt * k3, w1);
  const Eigen::Vector4d next = y + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  return Eigen::Quaterniond(next[0], next[1], next[2], next[3]).normalized();
}

namespace {

// The steps first..last, with each step's start attitude and midpoint rate
// kept when `states` and `mids` are given (the reverse pass needs them).
Eigen::Quaterniond Integrate(const double* t, const double* w, size_t first, size_t last,
                             std::vector<Eigen::Vector4d>* states, std::vector<Eigen::Vector3d>* mids) {
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  for (size_t i = first; i < last; ++i) {
    const Eigen::Vector3d wm = MidpointRate(t, w, first, last, i);
    if (states) states->push_back(AsVector(q)), mids->push_back(wm);
    q = RateStep(q, Eigen::Map<const Eigen::Vector3d>(w + 3 * i), wm, Eigen::Map<const Eigen::Vector3d>(w + 3 * (i + 1)),
                 t[i + 1] - t[i]);
  }
  return q;
}

}  // namespace

Eigen::Vector3d TurnedVector(const double* t, const double* w, size_t first, size_t last, const Eigen::Vector3d& v0,
                             std::vector<double>* jacobian) {
  std::vector<Eigen::Vector4d> states;
  std::vector<Eigen::Vector3d> mids;
  const Eigen::Quaterniond q = Integrate(t, w, first, last, jacobian ? &states : nullptr, &mids);
  const Eigen::Vector3d out = q.conjugate() * v0;
  if (!jacobian) return out;
  jacobian->assign(9 * (last - first + 1), 0.0);
  auto add = [&](size_t sample, const Eigen::Matrix3d& d) {  // d out / d w_sample
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) (*jacobian)[9 * (sample - first) + 3 * r + c] += d(r, c);
  };
  Eigen::Matrix<double, 3, 4> adjoint = TurnJacobian(AsVector(q), v0);  // d out / d q_k, from k = last down
  for (size_t i = last; i-- > first;) {
    Eigen::Matrix<double, 4, 13> step;
    StepJacobian(states[i - first], Eigen::Map<const Eigen::Vector3d>(w + 3 * i), mids[i - first],
                 Eigen::Map<const Eigen::Vector3d>(w + 3 * (i + 1)), t[i + 1] - t[i], &step);
    add(i, adjoint * step.middleCols<3>(4));
    add(i + 1, adjoint * step.middleCols<3>(10));
    const Eigen::Matrix3d dm = adjoint * step.middleCols<3>(7);
    const Midpoint m = MidpointWeights(t, first, last, i);
    for (size_t j = 0; j < m.count; ++j) add(m.first + j, m.weight[j] * dm);
    adjoint = adjoint * step.leftCols<4>();
  }
  return out;
}

Eigen::Quaterniond IntegrateRates(const double* t, const double* w, size_t first, size_t last) {
  return Integrate(t, w, first, last, nullptr, nullptr);
}

}  // namespace incal
