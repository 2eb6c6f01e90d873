// A triad's correction as one matrix and offset on the raw reading as the
// tool reports it, F = A r + c (axis mapping, per-axis scale and bias,
// matrix and alignment folded together): the form imu_tk and ArduPilot
// take. Only a normal form with no polynomial term beyond the linear one
// and no temperature terms has it.
#ifndef INCAL_AFFINE_FORM_H_
#define INCAL_AFFINE_FORM_H_

#include <string>

#include <Eigen/Core>

#include "export/export_source.h"

namespace incal {

struct AffineForm {
  Eigen::Matrix3d A = Eigen::Matrix3d::Identity();
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  std::string not_affine;  // why it is only the linear part, or "" when exact
};

// The affine form of `triad`; when the normal form is not affine (higher
// powers, temperature terms) A and c are its linear part at the reference
// temperature and not_affine says why.
AffineForm AffineFormOf(const ExportSource& s, int triad);

// A r + c.
inline Eigen::Vector3d Apply(const AffineForm& f, const double* raw) {
  return f.A * Eigen::Vector3d(raw[0], raw[1], raw[2]) + f.c;
}

}  // namespace incal

#endif  // INCAL_AFFINE_FORM_H_
