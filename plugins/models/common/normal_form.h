// The normal form (plugin_abi.h, docs/export.md) of the pieces the model
// plugins share: a per-axis scale and bias followed by the triangular L
// (linear21, polynomial triangular) or a full matrix and bias (full-matrix,
// polynomial full). Each term is one coefficient or a constant, so the
// host can state temperature terms exactly.
#ifndef INCAL_PLUGINS_MODELS_COMMON_NORMAL_FORM_H_
#define INCAL_PLUGINS_MODELS_COMMON_NORMAL_FORM_H_

#include "incal/plugin_abi.h"

namespace incal {
namespace models {

// u_i = B_i + K_i x_i;  v = L(q1, q2, q3) u.
inline void SetScaleBiasTriangular(const double* K, const double* B, const double* q, incal_normal_form_triad* t) {
  t->power = 1;
  for (int i = 0; i < 3; ++i) {
    t->poly[0][i] = B[i];
    t->poly[1][i] = K[i];
    t->bias[i] = 0.0;
  }
  const double L[9] = {1, 0, 0, q[2], 1, 0, q[1], q[0], 1};
  for (int i = 0; i < 9; ++i) t->matrix[i] = L[i];
}

// u_i = scale x_i;  v = M u + b  (M row-major, 9 values, then b).
inline void SetFullMatrix(double scale, const double* M_then_b, incal_normal_form_triad* t) {
  t->power = 1;
  for (int i = 0; i < 3; ++i) {
    t->poly[0][i] = 0.0;
    t->poly[1][i] = scale;
    t->bias[i] = M_then_b[9 + i];
  }
  for (int i = 0; i < 9; ++i) t->matrix[i] = M_then_b[i];
}

}  // namespace models
}  // namespace incal

#endif  // INCAL_PLUGINS_MODELS_COMMON_NORMAL_FORM_H_
