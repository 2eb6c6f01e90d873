// The sensor error terms a certificate judges: per-axis bias and scale of
// each triad, and the magnetometer's misalignment to the accelerometer,
// each with the one definition of how it changes a sensor's reading. The
// residual fit's design, the weighting functions and the QC bands all use
// that definition (docs/certificate.md, "Terms").
#ifndef INCAL_CERTIFICATE_SENSOR_TERMS_H_
#define INCAL_CERTIFICATE_SENSOR_TERMS_H_

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "data/triad.h"

namespace incal {

enum class TermKind { kBias, kScale, kMisalignment };

struct SensorTerm {
  const char* name;  // ABX ... MMZ
  Triad triad;
  TermKind kind;
  int axis;           // 0, 1, 2: X, Y, Z (for a misalignment, the rotation axis)
  const char* unit;   // of magnitudes in tool codes and certificates: m/s2, 1, nT, deg
  const char* what;   // for reports
};

// ABX ABY ABZ ASX ASY ASZ (accelerometer bias, scale), MBX MBY MBZ MSX MSY
// MSZ (magnetometer), MMX MMY MMZ (magnetometer-to-accelerometer
// misalignment about X, Y, Z).
const std::vector<SensorTerm>& AllSensorTerms();
// The term of that name, or null.
const SensorTerm* FindSensorTerm(const std::string& name);

// Reading of a sensor with error `magnitude` (in the term's unit) of one
// term, from the true vectors g (the corrected gravity unit; `gravity_unit_per_ms2`
// converts m/s2 to it) and b (nT):
//   bias: + magnitude on the axis; scale: x (1 + magnitude) on the axis;
//   misalignment: b rotated by `magnitude` degrees about the axis,
//   b + theta e_axis x b (small angle).
// Only the term's own triad changes.
void PerturbReading(const SensorTerm& term, double magnitude, double gravity_unit_per_ms2, Eigen::Vector3d* g,
                    Eigen::Vector3d* b);

}  // namespace incal

#endif  // INCAL_CERTIFICATE_SENSOR_TERMS_H_
