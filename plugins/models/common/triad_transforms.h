// Transforms shared by the model plugins with the founding paper's
// structure (linear21, polynomial triangular), templated for doubles and
// ceres::Jet:
//   L(q1, q2, q3) = [[1, 0, 0], [q3, 1, 0], [q2, q1, 1]]     non-orthogonality
//   R = I + S or exp(S), S = [[0, q4, -q5], [-q4, 0, q6], [q5, -q6, 0]]   misalignment
#ifndef INCAL_PLUGINS_MODELS_COMMON_TRIAD_TRANSFORMS_H_
#define INCAL_PLUGINS_MODELS_COMMON_TRIAD_TRANSFORMS_H_

#include <cmath>

namespace incal {
namespace models {

template <typename T>
void ApplyL(const T& q1, const T& q2, const T& q3, const T* u, T* v) {
  v[0] = u[0];
  v[1] = q3 * u[0] + u[1];
  v[2] = q2 * u[0] + q1 * u[1] + u[2];
}

template <typename T>
void ApplySmallAngleRotation(const T& q4, const T& q5, const T& q6, const T* v, T* f) {
  f[0] = v[0] + q4 * v[1] - q5 * v[2];
  f[1] = -q4 * v[0] + v[1] + q6 * v[2];
  f[2] = q5 * v[0] - q6 * v[1] + v[2];
}

// exp(S) by Rodrigues; S = [w]x with w = (-q6, -q5, -q4).
template <typename T>
void ApplyExactRotation(const T& q4, const T& q5, const T& q6, const T* v, T* f) {
  const T w[3] = {-q6, -q5, -q4};
  const T theta2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
  T a, b;  // sin(t)/t and (1 - cos(t))/t^2, by series near 0 (sqrt has no derivative there)
  if (theta2 < 1e-8) {
    a = T(1.0) - theta2 / 6.0 + theta2 * theta2 / 120.0;
    b = T(0.5) - theta2 / 24.0 + theta2 * theta2 / 720.0;
  } else {
    using std::cos;
    using std::sin;
    using std::sqrt;
    const T theta = sqrt(theta2);
    a = sin(theta) / theta;
    b = (T(1.0) - cos(theta)) / theta2;
  }
  const T c1[3] = {w[1] * v[2] - w[2] * v[1], w[2] * v[0] - w[0] * v[2], w[0] * v[1] - w[1] * v[0]};
  const T c2[3] = {w[1] * c1[2] - w[2] * c1[1], w[2] * c1[0] - w[0] * c1[2], w[0] * c1[1] - w[1] * c1[0]};
  for (int i = 0; i < 3; ++i) f[i] = v[i] + a * c1[i] + b * c2[i];
}

}  // namespace models
}  // namespace incal

#endif  // INCAL_PLUGINS_MODELS_COMMON_TRIAD_TRANSFORMS_H_
