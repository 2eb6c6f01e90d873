// Units of corrected vectors and of each coefficient, for outputs a person
// reads (coefficients.yaml, report.json, the printed summary).
#ifndef INCAL_COEFFICIENT_UNITS_H_
#define INCAL_COEFFICIENT_UNITS_H_

#include <string>

#include "geometry/geometry.h"

namespace incal {

// The corrected gravity unit: "g" when the reference gravity is 1,
// "m/s^2" when it is near 9.8, otherwise "gravity unit (G = <value>)"; ""
// when the config gives no gravity (a magnetometer alone).
std::string GravityUnit(const ReferenceField& ref);
constexpr const char* kMagneticUnit = "nT";

// A coefficient's unit from its kind and group (plugin_abi.h), with
// "/degC" or "/degC^2" for temperature terms of that power: scale and
// matrix terms per raw unit, biases and higher-order terms in the corrected
// unit, angles in rad.
std::string CoefficientUnit(int kind, int group, int temperature_power, const ReferenceField& ref);

}  // namespace incal

#endif  // INCAL_COEFFICIENT_UNITS_H_
