#include "incal/statistics.h"

#include <cmath>

namespace incal {

SummaryStats Summarise(const std::vector<std::optional<double>>& values) {
  SummaryStats s;
  double sum = 0, sum2 = 0;
  for (const auto& v : values) {
    if (!v) {
      ++s.excluded;
      continue;
    }
    ++s.n;
    sum += *v;
    sum2 += *v * *v;
    s.max_abs = std::max(s.max_abs, std::fabs(*v));
  }
  if (s.n == 0) return s;
  s.mean = sum / s.n;
  s.rms = std::sqrt(sum2 / s.n);
  double ss = 0;
  for (const auto& v : values)
    if (v) ss += (*v - s.mean) * (*v - s.mean);
  s.std = s.n > 1 ? std::sqrt(ss / (s.n - 1)) : 0.0;
  return s;
}

StationErrors AngleErrors(const ComputedAngles& c, const StandAngles& stand, double min_inc_deg) {
  StationErrors e;
  e.d_inc = WrapDegrees180(c.inc_deg - stand.inc_deg);
  const bool usable = stand.inc_deg >= min_inc_deg && stand.inc_deg <= 180.0 - min_inc_deg;
  if (usable && c.tf_deg) e.d_tf = WrapDegrees180(*c.tf_deg - stand.tf_deg);
  if (usable && c.azi_deg) e.d_azi = WrapDegrees180(*c.azi_deg - stand.azi_deg);
  return e;
}

AngleErrorStats SummariseErrors(const std::vector<StationErrors>& errors, bool with_azimuth) {
  std::vector<std::optional<double>> inc, tf, azi;
  for (const auto& e : errors) {
    inc.emplace_back(e.d_inc);
    tf.push_back(e.d_tf);
    azi.push_back(e.d_azi);
  }
  AngleErrorStats s;
  s.inc = Summarise(inc);
  s.tf = Summarise(tf);
  if (with_azimuth) s.azi = Summarise(azi);
  return s;
}

}  // namespace incal
