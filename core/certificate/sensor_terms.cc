#include "certificate/sensor_terms.h"

#include <Eigen/Geometry>

#include "geometry/geometry.h"

namespace incal {

const std::vector<SensorTerm>& AllSensorTerms() {
  static const std::vector<SensorTerm> terms = {
      {"ABX", Triad::kGravity, TermKind::kBias, 0, "m/s2", "accelerometer X bias"},
      {"ABY", Triad::kGravity, TermKind::kBias, 1, "m/s2", "accelerometer Y bias"},
      {"ABZ", Triad::kGravity, TermKind::kBias, 2, "m/s2", "accelerometer Z bias"},
      {"ASX", Triad::kGravity, TermKind::kScale, 0, "1", "accelerometer X scale"},
      {"ASY", Triad::kGravity, TermKind::kScale, 1, "1", "accelerometer Y scale"},
      {"ASZ", Triad::kGravity, TermKind::kScale, 2, "1", "accelerometer Z scale"},
      {"MBX", Triad::kMagnetic, TermKind::kBias, 0, "nT", "magnetometer X bias"},
      {"MBY", Triad::kMagnetic, TermKind::kBias, 1, "nT", "magnetometer Y bias"},
      {"MBZ", Triad::kMagnetic, TermKind::kBias, 2, "nT", "magnetometer Z bias"},
      {"MSX", Triad::kMagnetic, TermKind::kScale, 0, "1", "magnetometer X scale"},
      {"MSY", Triad::kMagnetic, TermKind::kScale, 1, "1", "magnetometer Y scale"},
      {"MSZ", Triad::kMagnetic, TermKind::kScale, 2, "1", "magnetometer Z scale"},
      {"MMX", Triad::kMagnetic, TermKind::kMisalignment, 0, "deg", "magnetometer misalignment about X"},
      {"MMY", Triad::kMagnetic, TermKind::kMisalignment, 1, "deg", "magnetometer misalignment about Y"},
      {"MMZ", Triad::kMagnetic, TermKind::kMisalignment, 2, "deg", "magnetometer misalignment about Z"},
  };
  return terms;
}

const SensorTerm* FindSensorTerm(const std::string& name) {
  for (const SensorTerm& t : AllSensorTerms())
    if (name == t.name) return &t;
  return nullptr;
}

void PerturbReading(const SensorTerm& term, double magnitude, double gravity_unit_per_ms2, Eigen::Vector3d* g,
                    Eigen::Vector3d* b) {
  Eigen::Vector3d& v = term.triad == Triad::kGravity ? *g : *b;
  switch (term.kind) {
    case TermKind::kBias:
      v[term.axis] += term.triad == Triad::kGravity ? magnitude * gravity_unit_per_ms2 : magnitude;
      break;
    case TermKind::kScale: v[term.axis] *= 1.0 + magnitude; break;
    case TermKind::kMisalignment: {
      const Eigen::Vector3d axis = Eigen::Vector3d::Unit(term.axis);
      v += Deg2Rad(magnitude) * axis.cross(v);
      break;
    }
  }
}

}  // namespace incal
