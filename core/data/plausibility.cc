#include "data/plausibility.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "base/errors.h"
#include "base/number_text.h"
#include "base/parallel_for.h"
#include "geometry/statistics.h"

namespace incal {
namespace {

std::string At(const Dataset& d, size_t s) { return d.Where(s); }

std::string Fmt(const char* format, double v) { return FormatPrintf(format, v); }

void CheckAngle(const Dataset& d, size_t s, const char* column, double v, double lo, double hi, const char* hint) {
  if (v >= lo && v <= hi) return;
  throw DataError(At(d, s) + ": column '" + column + "': " + Fmt("%.9g", v) + " is outside [" + Fmt("%g", lo) + ", " +
                  Fmt("%g", hi) + "] degrees" + hint);
}

// cos of the angle between a and b, clamped; -1 (180 deg) when either is zero.
double Cosine(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double n = a.norm() * b.norm();
  return n > 0 ? std::max(-1.0, std::min(1.0, a.dot(b) / n)) : -1.0;
}

// The median (as Median() takes it) of acos(c) in degrees, from the
// cosines: acos is decreasing, so the middle angles are the acos of the
// middle cosines, and only those one or two need it.
double MedianDegrees(std::vector<double> c) {
  if (c.empty()) return 0;
  const size_t m = c.size() / 2;
  std::nth_element(c.begin(), c.begin() + m, c.end());
  const double at_m = Rad2Deg(std::acos(c[m]));
  if (c.size() % 2) return at_m;
  const double below = Rad2Deg(std::acos(*std::max_element(c.begin(), c.begin() + m)));  // the angle above at_m
  return 0.5 * (below + at_m);
}

// Median angles between each station's raw triads and where the stand angles
// put gravity and the field, for the pairs asked, in one pass (the stand's
// directions computed once per station).
struct AnglePair {
  const std::vector<double>* raw;
  bool gravity_ref;
};
constexpr size_t kChunk = 8192;  // stations per unit of parallel work

std::vector<double> MedianAngles(const Dataset& d, const ReferenceField& ref, const std::vector<AnglePair>& pairs,
                                 const StandDirectionArrays& directions, int threads) {
  std::vector<std::vector<double>> cosines(pairs.size(), std::vector<double>(d.size()));
  const DipTrig dip(ref.dip_deg);
  ParallelForChunks(threads, d.size(), kChunk, [&](size_t, size_t first, size_t last) {
    for (size_t s = first; s < last; ++s) {
      const StandDirections t{Eigen::Map<const Eigen::Vector3d>(&directions.down[3 * s]),
                              Eigen::Map<const Eigen::Vector3d>(&directions.north[3 * s])};
      const Eigen::Vector3d field = ForwardField(t, dip, 1.0);
      for (size_t k = 0; k < pairs.size(); ++k) {
        const std::vector<double>& raw = *pairs[k].raw;
        const Eigen::Vector3d r(raw[3 * s], raw[3 * s + 1], raw[3 * s + 2]);
        cosines[k][s] = Cosine(r, pairs[k].gravity_ref ? t.down : field);
      }
    }
  });
  std::vector<double> out(pairs.size());
  ParallelFor(threads, pairs.size(), [&](size_t k, int) { out[k] = MedianDegrees(std::move(cosines[k])); });
  return out;
}

// The norms of a triad's raw readings and their median.
struct Norms {
  std::vector<double> norms;
  double median = 0;
};
Norms RawNorms(const Dataset& d, const std::vector<double>& raw, int threads) {
  Norms n;
  n.norms.resize(d.size());
  ParallelForChunks(threads, d.size(), kChunk, [&](size_t, size_t first, size_t last) {
    for (size_t s = first; s < last; ++s)
      n.norms[s] = Eigen::Vector3d(raw[3 * s], raw[3 * s + 1], raw[3 * s + 2]).norm();
  });
  n.median = Median(n.norms);
  return n;
}

void CheckNorms(const Dataset& d, const Norms& n, const char* columns, double factor) {
  const double m = n.median;
  const std::vector<double>& norms = n.norms;
  if (!(m > 0)) throw DataError(d.path + ": the raw " + std::string(columns) + " readings are all zero");
  for (size_t s = 0; s < d.size(); ++s)
    if (!(norms[s] <= m * factor && norms[s] >= m / factor))
      throw DataError(At(d, s) + ": columns " + columns + ": the reading's norm " + Fmt("%.6g", norms[s]) + " is " +
                      Fmt("%.3g", norms[s] / m) + " times the median over the dataset (" + Fmt("%.6g", m) +
                      "); a calibration stand keeps it within a factor of " + Fmt("%g", factor) +
                      ": a misread or corrupt value?");
}

}  // namespace

void CheckStandData(const Dataset& d, const ReferenceField& ref, bool ug, bool ub, const PlausibilityLimits& limits,
                    int threads, const StandDirectionArrays* given) {
  for (size_t s = 0; s < d.size(); ++s) {
    const StandAngles& a = d.angles[s];
    CheckAngle(d, s, "inc", a.inc_deg, 0, 180, "");
    CheckAngle(d, s, "tf", a.tf_deg, -180, 360, " (toolface is written in [0, 360) or [-180, 180))");
    CheckAngle(d, s, "azi", a.azi_deg, 0, 360, " (azimuth is written in [0, 360))");
  }
  {
    Norms g, b;  // both triads at once; checked in order
    ParallelFor(ug && ub ? threads : 1, 2, [&](size_t k, int) {
      if (k == 0 && ug) g = RawNorms(d, d.raw_g, 1);
      if (k == 1 && ub) b = RawNorms(d, d.raw_b, 1);
    });
    if (ug) CheckNorms(d, g, "gx, gy, gz", limits.norm_factor);
    if (ub) CheckNorms(d, b, "bx, by, bz", limits.norm_factor);
  }
  if (!ug) return;  // a magnetometer alone: no direction is checked
  StandDirectionArrays own;
  const bool complete = given && given->down.size() == 3 * d.size() && given->north.size() == 3 * d.size();
  if (!complete) own = AllStandDirections(d, ref.declination_deg, true, true, threads);
  const StandDirectionArrays& dirs = complete ? *given : own;
  if (!ub) {
    const double gg = MedianAngles(d, ref, {{&d.raw_g, true}}, dirs, threads)[0];
    if (gg > limits.direction_deg)
      throw DataError(d.path + ": columns gx, gy, gz do not point where the stand angles put gravity (median " +
                      Fmt("%.1f", gg) + " deg off); check dataset.axes and columns");
    return;
  }
  const std::vector<double> direct = MedianAngles(d, ref, {{&d.raw_g, true}, {&d.raw_b, false}}, dirs, threads);
  const double gg = direct[0], bb = direct[1];
  if (gg <= limits.direction_deg && bb <= limits.direction_deg) return;
  const std::vector<double> crossed = MedianAngles(d, ref, {{&d.raw_g, false}, {&d.raw_b, true}}, dirs, threads);
  const double gb = crossed[0], bg = crossed[1];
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
