#include "export/affine_form.h"

namespace incal {

AffineForm AffineFormOf(const ExportSource& s, int triad) {
  const incal_normal_form& nf = s.terms.by_power[0];
  const incal_normal_form_triad& t = nf.triad[triad];
  AffineForm f;
  bool nonlinear = false;
  for (uint32_t k = 2; k <= t.power; ++k)
    for (int i = 0; i < 3; ++i) nonlinear = nonlinear || t.poly[k][i] != 0;
  if (nonlinear) f.not_affine = "its polynomial terms (power " + std::to_string(t.power) + ")";
  if (s.terms.temperature_order() > 0)
    f.not_affine += std::string(f.not_affine.empty() ? "" : " and ") + "its temperature terms";
  Eigen::Matrix3d M;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) M(i, j) = t.matrix[3 * i + j];
  const Eigen::Vector3d a0(t.poly[0][0], t.poly[0][1], t.poly[0][2]);
  const Eigen::Vector3d a1(t.poly[1][0], t.poly[1][1], t.poly[1][2]);
  Eigen::Matrix3d align = Eigen::Matrix3d::Identity();
  if (triad == INCAL_TRIAD_MAGNETIC)
    for (int j = 0; j < 3; ++j) {
      const double e[3] = {j == 0 ? 1.0 : 0.0, j == 1 ? 1.0 : 0.0, j == 2 ? 1.0 : 0.0};
      double col[3];
      ApplyAlignment(nf.alignment_form, nf.alignment, e, col);
      for (int i = 0; i < 3; ++i) align(i, j) = col[i];
    }
  f.A = align * M * a1.asDiagonal() * s.axes;
  f.c = align * (M * a0 + Eigen::Vector3d(t.bias[0], t.bias[1], t.bias[2]));
  return f;
}

}  // namespace incal
