#include "geometry/statistics.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace incal {

void StatsAccumulator::Add(const std::optional<double>& v) {
  if (!v) {
    ++s_.excluded;
    return;
  }
  ++s_.n;
  const double d = *v - s_.mean;
  s_.mean += d / s_.n;
  m2_ += d * (*v - s_.mean);
  sum2_ += *v * *v;
  s_.max_abs = std::max(s_.max_abs, std::fabs(*v));
}

SummaryStats StatsAccumulator::Result() const {
  SummaryStats s = s_;
  if (s.n == 0) return s;
  s.rms = std::sqrt(sum2_ / s.n);
  s.std = s.n > 1 ? std::sqrt(m2_ / (s.n - 1)) : 0.0;
  return s;
}

namespace {
template <class T>
double MedianOf(std::vector<T> v) {
  if (v.empty()) return 0;
  const size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + m, v.end());
  const double hi = v[m];
  if (v.size() % 2) return hi;
  return 0.5 * (hi + *std::max_element(v.begin(), v.begin() + m));
}
}  // namespace

double Median(std::vector<double> v) { return MedianOf(std::move(v)); }
double Median(std::vector<float> v) { return MedianOf(std::move(v)); }

SummaryStats Summarise(const std::vector<std::optional<double>>& values) {
  StatsAccumulator a;
  for (const auto& v : values) a.Add(v);
  return a.Result();
}

StationErrors AngleErrors(const ComputedAngles& c, const StandAngles& stand, double min_inc_deg) {
  StationErrors e;
  e.d_inc = WrapDegrees180(c.inc_deg - stand.inc_deg);
  e.excluded = !(stand.inc_deg >= min_inc_deg && stand.inc_deg <= 180.0 - min_inc_deg);
  if (c.tf_deg) e.d_tf = WrapDegrees180(*c.tf_deg - stand.tf_deg);
  if (c.azi_deg) e.d_azi = WrapDegrees180(*c.azi_deg - stand.azi_deg);
  return e;
}

AngleErrorStats SummariseErrors(const std::vector<StationErrors>& errors, bool with_azimuth,
                                const std::vector<bool>& mask, bool select) {
  AngleErrorAccumulator a;
  for (size_t i = 0; i < errors.size(); ++i)
    if (mask.empty() || mask[i] == select) a.Add(errors[i]);
  return a.Result(with_azimuth);
}

AngleErrorStats SummariseErrors(const std::vector<StationErrors>& errors, bool with_azimuth) {
  return SummariseErrors(errors, with_azimuth, {}, true);
}

}  // namespace incal
