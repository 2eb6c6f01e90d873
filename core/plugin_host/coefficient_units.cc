#include "plugin_host/coefficient_units.h"

#include <cmath>
#include <cstdio>

#include "incal/plugin_abi.h"

namespace incal {

std::string GravityUnit(const ReferenceField& ref) {
  if (!ref.has_gravity) return "";  // a magnetometer alone
  if (std::fabs(ref.gravity - 1.0) < 0.05) return "g";
  if (std::fabs(ref.gravity - 9.80665) < 0.1) return "m/s^2";
  char buf[64];
  std::snprintf(buf, sizeof buf, "gravity unit (G = %g)", ref.gravity);
  return buf;
}

std::string CoefficientUnit(int kind, int group, int temperature_power, const ReferenceField& ref) {
  const std::string corrected =
      group == INCAL_GROUP_MAGNETIC ? kMagneticUnit : group == INCAL_GROUP_RATE ? "rad/s" : GravityUnit(ref);
  std::string unit;
  switch (kind) {
    case INCAL_KIND_SCALE:
    case INCAL_KIND_MATRIX: unit = corrected + " per raw unit"; break;
    case INCAL_KIND_BIAS:
    case INCAL_KIND_NONLINEAR: unit = corrected; break;
    case INCAL_KIND_ANGLE: unit = "rad"; break;
    default: unit = "model-defined"; break;
  }
  if (temperature_power == 1) unit += "/degC";
  if (temperature_power == 2) unit += "/degC^2";
  return unit;
}

}  // namespace incal
