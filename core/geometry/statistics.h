// Angle-error statistics (docs/conventions.md, "Angle errors and
// statistics").
#ifndef INCAL_STATISTICS_H_
#define INCAL_STATISTICS_H_

#include <limits>
#include <optional>
#include <vector>

#include "geometry/geometry.h"

namespace incal {

struct SummaryStats {
  size_t n = 0;         // values used
  size_t excluded = 0;  // stations left out (near vertical, or undefined)
  double mean = 0, std = 0, rms = 0, max_abs = 0;  // std about the mean (n - 1); rms about zero
};

// Streaming statistics (Welford for mean and std): no copies of the data.
class StatsAccumulator {
 public:
  void Add(const std::optional<double>& v);
  SummaryStats Result() const;

 private:
  SummaryStats s_;
  double m2_ = 0, sum2_ = 0;
};

// Median (of a copy; 0 for no values; the mean of the middle two for an
// even count).
double Median(std::vector<double> values);
// The same of single-precision values (a large fit's residual magnitudes).
double Median(std::vector<float> values);

// Statistics of the values that are present.
SummaryStats Summarise(const std::vector<std::optional<double>>& values);

struct AngleErrorStats {
  SummaryStats inc, tf, azi;
};

// Per-station wrapped angle errors of computed vs stand angles. Toolface and
// azimuth errors are empty only where the computed angle is undefined;
// stations whose stand inclination is within min_inc_deg of vertical (0 or
// 180) keep their errors but are `excluded` from the toolface and azimuth
// statistics, where sigma/(G sin I) would swamp them.
// An angle that may be undefined, in 8 bytes (NaN for none) where a
// std::optional<double> takes 16: two per station and state on large fits.
class OptionalAngle {
 public:
  OptionalAngle() = default;
  OptionalAngle(double v) : v_(v) {}  // NOLINT: an angle where an optional one is expected
  explicit operator bool() const { return v_ == v_; }
  bool has_value() const { return v_ == v_; }
  double operator*() const { return v_; }
  operator std::optional<double>() const {  // NOLINT
    return has_value() ? std::optional<double>(v_) : std::nullopt;
  }

 private:
  double v_ = std::numeric_limits<double>::quiet_NaN();
};

struct StationErrors {
  double d_inc = 0;
  OptionalAngle d_tf, d_azi;
  bool excluded = false;
};
StationErrors AngleErrors(const ComputedAngles& computed, const StandAngles& stand, double min_inc_deg);

AngleErrorStats SummariseErrors(const std::vector<StationErrors>& errors, bool with_azimuth);

// The same a station at a time (for data streamed in blocks).
class AngleErrorAccumulator {
 public:
  void Add(const StationErrors& e) {
    inc_.Add(e.d_inc);
    tf_.Add(e.excluded ? std::nullopt : std::optional<double>(e.d_tf));
    azi_.Add(e.excluded ? std::nullopt : std::optional<double>(e.d_azi));
  }
  AngleErrorStats Result(bool with_azimuth) const {
    AngleErrorStats s;
    s.inc = inc_.Result();
    s.tf = tf_.Result();
    if (with_azimuth) s.azi = azi_.Result();
    return s;
  }

 private:
  StatsAccumulator inc_, tf_, azi_;
};
// The same over the stations whose mask entry equals `select`.
AngleErrorStats SummariseErrors(const std::vector<StationErrors>& errors, bool with_azimuth,
                                const std::vector<bool>& mask, bool select);

}  // namespace incal

#endif  // INCAL_STATISTICS_H_
