// A model's correction in the normal form (plugin_abi.h, docs/export.md),
// with its temperature terms: what `incal export` writes out.
#ifndef INCAL_NORMAL_FORM_H_
#define INCAL_NORMAL_FORM_H_

#include <cmath>
#include <vector>

#include "incal/plugin_abi.h"
#include "plugin_host/model.h"
#include "plugin_host/temperature_terms.h"

namespace incal {

// term(T) = sum_k by_power[k] * (T - reference_c)^k for every term (poly,
// matrix, bias, alignment angles); by_power[0] alone without temperature
// terms. `power` and `alignment_form` are by_power[0]'s.
struct NormalFormTerms {
  std::vector<incal_normal_form> by_power;
  double reference_c = 25.0;
  uint32_t triads = 0;  // INCAL_TRIAD_BIT set the coefficients correct
  int temperature_order() const { return static_cast<int>(by_power.size()) - 1; }
};

// The normal form of `model` with coefficients `params` (the model's, with
// temperature blocks as TemperatureTerms lays them out). A model's form is
// affine in its coefficients (every shipped one is: each term is one
// coefficient times a constant, or a constant), so block k's terms are
// N(p_k) - N(0); that is checked at two temperatures, and a model whose form
// is not affine is refused with temperature terms (ConfigError). Throws
// ConfigError naming the model when it has no normal form.
NormalFormTerms StateNormalForm(const Model& model, const std::vector<double>& params, const TemperatureSpec& t);

// The terms at one temperature (ignored without temperature terms).
incal_normal_form NormalFormAt(const NormalFormTerms& terms, double temperature_c);

// Every value of a normal form in a fixed order (what the affine checks and
// the exports walk): per triad poly[0..power], matrix, bias; then alignment.
std::vector<double> NormalFormValues(const incal_normal_form& nf);

// The normal form applied to one raw reading of a triad (tool axes), in T
// (double, or float for what a float32 export computes). The arithmetic is
// written as the C export writes it, operation for operation.
template <typename T>
void ApplyNormalFormTriad(const incal_normal_form_triad& nt, const T* x, T* v) {
  T u[3];
  for (int i = 0; i < 3; ++i) {
    T sum = T(nt.poly[0][i]), xk = T(1);
    for (uint32_t k = 1; k <= nt.power; ++k) {
      xk = xk * x[i];
      sum = sum + T(nt.poly[k][i]) * xk;
    }
    u[i] = sum;
  }
  for (int i = 0; i < 3; ++i)
    v[i] = T(nt.matrix[3 * i]) * u[0] + T(nt.matrix[3 * i + 1]) * u[1] + T(nt.matrix[3 * i + 2]) * u[2] +
           T(nt.bias[i]);
}

// F = A v for the magnetometer (A from the alignment, plugin_abi.h).
template <typename T>
void ApplyAlignment(uint32_t form, const double* angles, const T* v, T* f) {
  const T q4 = T(angles[0]), q5 = T(angles[1]), q6 = T(angles[2]);
  if (form == INCAL_ALIGNMENT_NONE) {
    for (int i = 0; i < 3; ++i) f[i] = v[i];
  } else if (form == INCAL_ALIGNMENT_SMALL_ANGLE) {
    f[0] = v[0] + q4 * v[1] - q5 * v[2];
    f[1] = -q4 * v[0] + v[1] + q6 * v[2];
    f[2] = q5 * v[0] - q6 * v[1] + v[2];
  } else {  // Rodrigues, w = (-q6, -q5, -q4): exp([w]x) v
    const T w[3] = {-q6, -q5, -q4};
    const T t2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
    T a, b;
    if (t2 < T(1e-8)) {
      a = T(1) - t2 / T(6) + t2 * t2 / T(120);
      b = T(0.5) - t2 / T(24) + t2 * t2 / T(720);
    } else {
      const T t = std::sqrt(t2);
      a = std::sin(t) / t;
      b = (T(1) - std::cos(t)) / t2;
    }
    const T c1[3] = {w[1] * v[2] - w[2] * v[1], w[2] * v[0] - w[0] * v[2], w[0] * v[1] - w[1] * v[0]};
    const T c2[3] = {w[1] * c1[2] - w[2] * c1[1], w[2] * c1[0] - w[0] * c1[2], w[0] * c1[1] - w[1] * c1[0]};
    for (int i = 0; i < 3; ++i) f[i] = v[i] + a * c1[i] + b * c2[i];
  }
}

// Corrected gravity (g) and field (b) from raw readings (either may be
// null when its triad is not corrected).
template <typename T>
void ApplyNormalForm(const incal_normal_form& nf, const T* raw_g, const T* raw_b, T* g, T* b) {
  if (raw_g) ApplyNormalFormTriad(nf.triad[INCAL_TRIAD_GRAVITY], raw_g, g);
  if (raw_b) {
    T v[3];
    ApplyNormalFormTriad(nf.triad[INCAL_TRIAD_MAGNETIC], raw_b, v);
    ApplyAlignment(nf.alignment_form, nf.alignment, v, b);
  }
}

}  // namespace incal

#endif  // INCAL_NORMAL_FORM_H_
