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

// The rate midway between samples i and i + 1: the cubic through the four
// samples nearest that step within [first, last] (Lagrange on their times).
Eigen::Vector3d MidpointRate(const double* t, const double* w, size_t first, size_t last, size_t i) {
  if (last - first < 3) return 0.5 * (Eigen::Map<const Eigen::Vector3d>(w + 3 * i) +
                                      Eigen::Map<const Eigen::Vector3d>(w + 3 * (i + 1)));
  size_t a = i > first ? i - 1 : first;
  if (a + 3 > last) a = last - 3;
  const double tm = 0.5 * (t[i] + t[i + 1]);
  Eigen::Vector3d out = Eigen::Vector3d::Zero();
  for (size_t j = a; j < a + 4; ++j) {
    double l = 1.0;
    for (size_t k = a; k < a + 4; ++k)
      if (k != j) l *= (tm - t[k]) / (t[j] - t[k]);
    out += l * Eigen::Map<const Eigen::Vector3d>(w + 3 * j);
  }
  return out;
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

Eigen::Quaterniond IntegrateRates(const double* t, const double* w, size_t first, size_t last) {
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  for (size_t i = first; i < last; ++i)
    q = RateStep(q, Eigen::Map<const Eigen::Vector3d>(w + 3 * i), MidpointRate(t, w, first, last, i),
                 Eigen::Map<const Eigen::Vector3d>(w + 3 * (i + 1)), t[i + 1] - t[i]);
  return q;
}

}  // namespace incal
