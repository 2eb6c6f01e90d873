#include "geometry/rate_integration.h"

#include <cmath>

namespace incal {
namespace {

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

// dq/dt = q (x) (0, w) / 2 for q = (w, x, y, z), in scalars: the forward
// pass runs it four times a sample, and a fit's evaluations are mostly this.
inline void ScalarDerivative(const double* y, const double* w, double* d) {
  d[0] = -0.5 * (y[1] * w[0] + y[2] * w[1] + y[3] * w[2]);
  d[1] = 0.5 * (y[0] * w[0] + y[2] * w[2] - y[3] * w[1]);
  d[2] = 0.5 * (y[0] * w[1] + y[3] * w[0] - y[1] * w[2]);
  d[3] = 0.5 * (y[0] * w[2] + y[1] * w[1] - y[2] * w[0]);
}

// One classical Runge-Kutta step of length h from y with rates w0, wm, w1
// at its start, midpoint and end: the stages' states s2..s4 and
// derivatives k1..k4 (the reverse pass needs them), and the end before
// renormalisation with its norm.
struct RkStages {
  double k1[4], k2[4], k3[4], k4[4], s2[4], s3[4], s4[4], next[4], norm;
  RkStages(const double* y, const double* w0, const double* wm, const double* w1, double h) {
    ScalarDerivative(y, w0, k1);
    for (int i = 0; i < 4; ++i) s2[i] = y[i] + 0.5 * h * k1[i];
    ScalarDerivative(s2, wm, k2);
    for (int i = 0; i < 4; ++i) s3[i] = y[i] + 0.5 * h * k2[i];
    ScalarDerivative(s3, wm, k3);
    for (int i = 0; i < 4; ++i) s4[i] = y[i] + h * k3[i];
    ScalarDerivative(s4, w1, k4);
    double norm2 = 0;
    for (int i = 0; i < 4; ++i) next[i] = y[i] + h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]), norm2 += next[i] * next[i];
    norm = std::sqrt(norm2);
  }
};

// The derivative is bilinear: F(w) y = B(y) w, with
// F(w) = [[0, -w'], [w, -[w]x]] / 2 and B(y) = [[-v'], [a I + [v]x]] / 2 for y = (a, v).
// Row vector l (4) times F(w) and times B(y), in scalars: the reverse pass
// runs them 8 times a sample.
inline void TimesRateMatrix(const double* l, const double* w, double* out) {
  out[0] = 0.5 * (l[1] * w[0] + l[2] * w[1] + l[3] * w[2]);
  out[1] = 0.5 * (-l[0] * w[0] - l[2] * w[2] + l[3] * w[1]);
  out[2] = 0.5 * (-l[0] * w[1] + l[1] * w[2] - l[3] * w[0]);
  out[3] = 0.5 * (-l[0] * w[2] - l[1] * w[1] + l[2] * w[0]);
}
inline void AddTimesStateMatrix(const double* l, const double* y, double* out) {
  out[0] += 0.5 * (-l[0] * y[1] + l[1] * y[0] + l[2] * y[3] - l[3] * y[2]);
  out[1] += 0.5 * (-l[0] * y[2] - l[1] * y[3] + l[2] * y[0] + l[3] * y[1]);
  out[2] += 0.5 * (-l[0] * y[3] + l[1] * y[2] - l[2] * y[1] + l[3] * y[0]);
}

// One step in reverse: given lam = d out / d (the step's end, renormalised),
// returns d out / d (its start) and adds d out / d w0, wm, w1 to g0, gm,
// g1 (row-major 3 x 3). Each stage is bilinear in (y, w),
// d f = F(w) dy + B(y) dw, so the adjoint runs back through the four
// stages at the cost of about two forward steps (3 output rows, not the
// 13 columns of a forward tangent).
Eigen::Matrix<double, 3, 4> StepAdjoint(const Eigen::Vector4d& y4, const Eigen::Vector3d& w0, const Eigen::Vector3d& wm,
                                        const Eigen::Vector3d& w1, double h, const Eigen::Matrix<double, 3, 4>& lam,
                                        double* g0, double* gm, double* g1) {
  const double* y = y4.data();
  const RkStages st(y, w0.data(), wm.data(), w1.data(), h);
  const double *s2 = st.s2, *s3 = st.s3, *s4 = st.s4, norm = st.norm;
  double n[4];
  for (int i = 0; i < 4; ++i) n[i] = st.next[i] / norm;
  Eigen::Matrix<double, 3, 4> out;
  for (int r = 0; r < 3; ++r) {
    double l[4], ln = 0;
    for (int i = 0; i < 4; ++i) l[i] = lam(r, i), ln += l[i] * n[i];
    double ly[4], lk1[4], lk2[4], lk3[4], lk4[4], t[4];
    for (int i = 0; i < 4; ++i) {
      const double lnext = (l[i] - ln * n[i]) / norm;
      ly[i] = lnext, lk1[i] = lnext * h / 6.0, lk2[i] = lk3[i] = lnext * h / 3.0, lk4[i] = lnext * h / 6.0;
    }
    AddTimesStateMatrix(lk4, s4, g1 + 3 * r);
    TimesRateMatrix(lk4, w1.data(), t);
    for (int i = 0; i < 4; ++i) ly[i] += t[i], lk3[i] += h * t[i];
    AddTimesStateMatrix(lk3, s3, gm + 3 * r);
    TimesRateMatrix(lk3, wm.data(), t);
    for (int i = 0; i < 4; ++i) ly[i] += t[i], lk2[i] += 0.5 * h * t[i];
    AddTimesStateMatrix(lk2, s2, gm + 3 * r);
    TimesRateMatrix(lk2, wm.data(), t);
    for (int i = 0; i < 4; ++i) ly[i] += t[i], lk1[i] += 0.5 * h * t[i];
    AddTimesStateMatrix(lk1, y, g0 + 3 * r);
    TimesRateMatrix(lk1, w0.data(), t);
    for (int i = 0; i < 4; ++i) out(r, i) = ly[i] + t[i];
  }
  return out;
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
  const double y[4] = {q.w(), q.x(), q.y(), q.z()};
  const RkStages st(y, w0.data(), wm.data(), w1.data(), dt);
  const double inv = 1.0 / st.norm;
  return Eigen::Quaterniond(st.next[0] * inv, st.next[1] * inv, st.next[2] * inv, st.next[3] * inv);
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
  auto add = [&](size_t sample, const double* d, double weight) {  // d out / d w_sample += weight d (row-major)
    double* j = &(*jacobian)[9 * (sample - first)];
    for (int k = 0; k < 9; ++k) j[k] += weight * d[k];
  };
  Eigen::Matrix<double, 3, 4> adjoint = TurnJacobian(AsVector(q), v0);  // d out / d q_k, from k = last down
  for (size_t i = last; i-- > first;) {
    double g0[9] = {}, gm[9] = {}, g1[9] = {};
    adjoint = StepAdjoint(states[i - first], Eigen::Map<const Eigen::Vector3d>(w + 3 * i), mids[i - first],
                          Eigen::Map<const Eigen::Vector3d>(w + 3 * (i + 1)), t[i + 1] - t[i], adjoint, g0, gm, g1);
    add(i, g0, 1.0);
    add(i + 1, g1, 1.0);
    const Midpoint& m = weights[i - first];
    for (size_t j = 0; j < m.count; ++j) add(m.first + j, gm, m.weight[j]);
  }
  return out;
}

Eigen::Quaterniond IntegrateRates(const double* t, const double* w, size_t first, size_t last) {
  return Integrate(t, w, first, last, nullptr, nullptr);
}

}  // namespace incal
