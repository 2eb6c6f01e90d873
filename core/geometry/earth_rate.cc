#include "geometry/earth_rate.h"

namespace incal {
namespace {

// Earth's rotation as a field for ForwardMagnetic: towards true north,
// dipping -latitude.
ReferenceField EarthRateField(double latitude_deg) {
  ReferenceField f;
  f.field_nT = kEarthRateRadPerS;  // the "total" of the field: rad/s here
  f.dip_deg = -latitude_deg;
  f.declination_deg = 0.0;  // the azimuth is true already
  return f;
}

}  // namespace

Eigen::Vector3d EarthRateInToolFrame(const StandAngles& a, double latitude_deg) {
  return ForwardMagnetic(a, EarthRateField(latitude_deg));
}

std::optional<double> GyroCompassAzimuth(const Eigen::Vector3d& g, const Eigen::Vector3d& w) {
  const Eigen::Vector3d down = g.normalized();
  if (!((w - w.dot(down) * down).norm() > 1e-9 * w.norm())) return std::nullopt;
  return InverseAngles(g, w).azi_deg;
}

}  // namespace incal
