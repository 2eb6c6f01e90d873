// Earth's rotation as a rate gyro triad at rest on a stand sees it, and the
// gyro-compass azimuth computed from gravity and that rate (issue 27: the
// reference of a gyro's stand calibration, and the azimuth a north-seeking
// gyro gives where magnetic azimuth is unusable).
//
// In local north-east-down axes Earth's rotation is Omega (cos(lat), 0,
// -sin(lat)): it points north and, in the northern hemisphere, up. That is
// a "field" of total Omega whose dip (positive down) is -lat towards true
// north, so the tool-frame rate is the magnetic forward model of that field,
// and the gyro-compass azimuth is the magnetic azimuth formula applied to it
// (only the rate's horizontal part enters it).
#ifndef INCAL_GEOMETRY_EARTH_RATE_H_
#define INCAL_GEOMETRY_EARTH_RATE_H_

#include <optional>

#include <Eigen/Core>

#include "geometry/geometry.h"

namespace incal {

constexpr double kEarthRateRadPerS = 7.292115e-5;  // sidereal rotation (IERS / WGS 84)

// Earth's rotation in tool axes (rad/s) at stand angles `a` (true azimuth)
// and geodetic latitude `latitude_deg` (north positive).
Eigen::Vector3d EarthRateInToolFrame(const StandAngles& a, double latitude_deg);

// The true azimuth (deg, [0, 360)) from gravity `g` and Earth's rate `w` in
// tool axes; empty where it is undefined (vertical, or a rate with no
// horizontal part: at a pole).
std::optional<double> GyroCompassAzimuth(const Eigen::Vector3d& g, const Eigen::Vector3d& w);

}  // namespace incal

#endif  // INCAL_GEOMETRY_EARTH_RATE_H_
