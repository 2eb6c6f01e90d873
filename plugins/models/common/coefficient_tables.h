// Coefficient tables shared by the in-tree models, so that the founding
// paper's 21 names (linear21, polynomial triangular) and the full-matrix 24
// (full-matrix, polynomial full) are written once, with their group, kind
// and sensor axis.
#ifndef INCAL_PLUGINS_MODELS_COMMON_COEFFICIENT_TABLES_H_
#define INCAL_PLUGINS_MODELS_COMMON_COEFFICIENT_TABLES_H_

#include <string>
#include <vector>

#include "incal/model_sdk.h"

namespace incal {
namespace models {

struct CoefficientLayout {
  std::vector<sdk::Coefficient> coefficients;
  std::vector<size_t> columns[3];  // per triad (incal_triad), ascending
};

// K_Gx K_Gy K_Gz B_Gx B_Gy B_Gz K_Bx K_By K_Bz B_Bx B_By B_Bz
// Qg1 Qg2 Qg3 Qb1 Qb2 Qb3 Qr4 Qr5 Qr6 (angles in radians).
inline CoefficientLayout Linear21Layout() {
  CoefficientLayout l;
  const char* axes = "xyz";
  for (int t = 0; t < 2; ++t) {
    const std::string tri = t == 0 ? "G" : "B";
    const incal_group g = t == 0 ? INCAL_GROUP_GRAVITY : INCAL_GROUP_MAGNETIC;
    for (int a = 0; a < 3; ++a) l.coefficients.push_back({"K_" + tri + axes[a], g, INCAL_KIND_SCALE, a});
    for (int a = 0; a < 3; ++a) l.coefficients.push_back({"B_" + tri + axes[a], g, INCAL_KIND_BIAS, a});
  }
  for (int i = 1; i <= 3; ++i) l.coefficients.push_back({"Qg" + std::to_string(i), INCAL_GROUP_GRAVITY, INCAL_KIND_ANGLE});
  for (int i = 1; i <= 3; ++i) l.coefficients.push_back({"Qb" + std::to_string(i), INCAL_GROUP_MAGNETIC, INCAL_KIND_ANGLE});
  for (int i = 4; i <= 6; ++i) l.coefficients.push_back({"Qr" + std::to_string(i), INCAL_GROUP_ALIGNMENT, INCAL_KIND_ANGLE});
  l.columns[0] = {0, 1, 2, 3, 4, 5, 12, 13, 14};
  l.columns[1] = {6, 7, 8, 9, 10, 11, 15, 16, 17, 18, 19, 20};
  return l;
}

// The rate triad in linear21's structure, appended at `first` (ABI 2.2):
// K_Wx K_Wy K_Wz B_Wx B_Wy B_Wz Qw1 Qw2 Qw3 (non-orthogonality) Qw4 Qw5 Qw6
// (the gyro's alignment onto the accelerometer), all in group `rate`.
inline void AppendLinearRateTriad(CoefficientLayout* l) {
  const size_t first = l->coefficients.size();
  const char* axes = "xyz";
  for (int a = 0; a < 3; ++a) l->coefficients.push_back({std::string("K_W") + axes[a], INCAL_GROUP_RATE, INCAL_KIND_SCALE, a});
  for (int a = 0; a < 3; ++a) l->coefficients.push_back({std::string("B_W") + axes[a], INCAL_GROUP_RATE, INCAL_KIND_BIAS, a});
  for (int i = 1; i <= 6; ++i) l->coefficients.push_back({"Qw" + std::to_string(i), INCAL_GROUP_RATE, INCAL_KIND_ANGLE});
  l->columns[2].clear();
  for (size_t i = 0; i < 12; ++i) l->columns[2].push_back(first + i);
}

// M_G11 .. M_G33 (row-major) b_Gx b_Gy b_Gz, then the same for B.
inline CoefficientLayout FullMatrixLayout() {
  CoefficientLayout l;
  const char* axes = "xyz";
  for (int t = 0; t < 2; ++t) {
    const std::string tri = t == 0 ? "G" : "B";
    const incal_group g = t == 0 ? INCAL_GROUP_GRAVITY : INCAL_GROUP_MAGNETIC;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        l.coefficients.push_back(
            {"M_" + tri + std::to_string(i + 1) + std::to_string(j + 1), g, INCAL_KIND_MATRIX, i == j ? i : -1});
    for (int a = 0; a < 3; ++a) l.coefficients.push_back({"b_" + tri + axes[a], g, INCAL_KIND_BIAS, a});
    for (size_t i = 0; i < 12; ++i) l.columns[t].push_back(12 * t + i);
  }
  return l;
}

}  // namespace models
}  // namespace incal

#endif  // INCAL_PLUGINS_MODELS_COMMON_COEFFICIENT_TABLES_H_
