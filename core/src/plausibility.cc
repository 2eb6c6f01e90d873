#include "incal/plausibility.h"
#include "incal/number_text.h"

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "incal/errors.h"
#include "incal/statistics.h"

namespace incal {
namespace {

std::string At(const Dataset& d, size_t s) { return d.path + ":" + std::to_string(d.line[s]); }

std::string Fmt(const char* format, double v) { return FormatPrintf(format, v); }

void CheckAngle(const Dataset& d, size_t s, const char* column, double v, double lo, double hi, const char* hint) {
  if (v >= lo && v <= hi) return;
  throw DataError(At(d, s) + ": column '" + column + "': " + Fmt("%.9g", v) + " is outside [" + Fmt("%g", lo) + ", " +
                  Fmt("%g", hi) + "] degrees" + hint);
}

double Degrees(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double n = a.norm() * b.norm();
  return n > 0 ? Rad2Deg(std::acos(std::max(-1.0, std::min(1.0, a.dot(b) / n)))) : 180.0;
}

// Median angle between each station's raw triad and a reference vector.
double MedianAngle(const Dataset& d, const std::vector<double>& raw, const ReferenceField& ref, bool gravity_ref) {
  std::vector<double> angles(d.size());
  const DipTrig dip(ref.dip_deg);
  for (size_t s = 0; s < d.size(); ++s) {
    const Eigen::Vector3d r(raw[3 * s], raw[3 * s + 1], raw[3 * s + 2]);
    const StandDirections t = Directions(d.angles[s], ref.declination_deg);
    angles[s] = Degrees(r, gravity_ref ? Eigen::Vector3d(t.down) : ForwardField(t, dip, 1.0));
  }
  return Median(std::move(angles));
}

void CheckNorms(const Dataset& d, const std::vector<double>& raw, const char* columns, double factor) {
  std::vector<double> norms(d.size());
  for (size_t s = 0; s < d.size(); ++s) norms[s] = Eigen::Vector3d(raw[3 * s], raw[3 * s + 1], raw[3 * s + 2]).norm();
  const double m = Median(norms);
  if (!(m > 0)) throw DataError(d.path + ": the raw " + std::string(columns) + " readings are all zero");
  for (size_t s = 0; s < d.size(); ++s)
    if (!(norms[s] <= m * factor && norms[s] >= m / factor))
      throw DataError(At(d, s) + ": columns " + columns + ": the reading's norm " + Fmt("%.6g", norms[s]) + " is " +
                      Fmt("%.3g", norms[s] / m) + " times the median over the dataset (" + Fmt("%.6g", m) +
                      "); a calibration stand keeps it within a factor of " + Fmt("%g", factor) +
                      ": a misread or corrupt value?");
}

}  // namespace

void CheckStandData(const Dataset& d, const ReferenceField& ref, bool ug, bool ub, const PlausibilityLimits& limits) {
  for (size_t s = 0; s < d.size(); ++s) {
    const StandAngles& a = d.angles[s];
    CheckAngle(d, s, "inc", a.inc_deg, 0, 180, "");
    CheckAngle(d, s, "tf", a.tf_deg, -180, 360, " (toolface is written in [0, 360) or [-180, 180))");
    CheckAngle(d, s, "azi", a.azi_deg, 0, 360, " (azimuth is written in [0, 360))");
  }
  if (ug) CheckNorms(d, d.raw_g, "gx, gy, gz", limits.norm_factor);
  if (ub) CheckNorms(d, d.raw_b, "bx, by, bz", limits.norm_factor);
  if (!(ug && ub)) {
    if (ug && MedianAngle(d, d.raw_g, ref, true) > limits.direction_deg)
      throw DataError(d.path + ": columns gx, gy, gz do not point where the stand angles put gravity (median " +
                      Fmt("%.1f", MedianAngle(d, d.raw_g, ref, true)) + " deg off); check dataset.axes and columns");
    return;
  }
  const double gg = MedianAngle(d, d.raw_g, ref, true), bb = MedianAngle(d, d.raw_b, ref, false);
  if (gg <= limits.direction_deg && bb <= limits.direction_deg) return;
  const double gb = MedianAngle(d, d.raw_g, ref, false), bg = MedianAngle(d, d.raw_b, ref, true);
  if (gb <= limits.direction_deg && bg <= limits.direction_deg)
    throw DataError(d.path + ": the accelerometer and magnetometer columns look swapped: gx, gy, gz point along the "
                    "magnetic field (median " + Fmt("%.1f", gb) + " deg) and bx, by, bz along gravity (median " +
                    Fmt("%.1f", bg) + " deg); check dataset.columns");
  throw DataError(d.path + ": the raw triads do not point where the stand angles put the field: median angle " +
                  Fmt("%.1f", gg) + " deg for gx, gy, gz against gravity and " + Fmt("%.1f", bb) +
                  " deg for bx, by, bz against the magnetic field (a calibrated tool is within a few degrees, the "
                  "limit is " + Fmt("%g", limits.direction_deg) + "); check dataset.axes, the column mapping and the "
                  "reference dip and declination");
}

}  // namespace incal
