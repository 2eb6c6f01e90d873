#include "data/static_intervals.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "base/errors.h"
#include "base/number_text.h"
#include "geometry/statistics.h"

namespace incal {

std::vector<double> WindowedVarianceNorm(const std::vector<double>& xyz, size_t window) {
  const size_t n = xyz.size() / 3, h = window / 2;
  // Prefix sums of x - x0 and its square (x0 the first sample: counts near
  // 33000 would otherwise cancel catastrophically in E[x^2] - E[x]^2).
  std::vector<double> s1(3 * (n + 1), 0.0), s2(3 * (n + 1), 0.0);
  for (size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) {
      const double v = xyz[3 * i + k] - xyz[k];
      s1[3 * (i + 1) + k] = s1[3 * i + k] + v;
      s2[3 * (i + 1) + k] = s2[3 * i + k] + v * v;
    }
  std::vector<double> out(n);
  for (size_t i = 0; i < n; ++i) {
    const size_t a = i >= h ? i - h : 0, b = std::min(n, i + h + 1), m = b - a;
    double ss = 0;
    for (int k = 0; k < 3; ++k) {
      const double mean = (s1[3 * b + k] - s1[3 * a + k]) / m;
      const double var = m > 1 ? std::max(0.0, (s2[3 * b + k] - s2[3 * a + k] - m * mean * mean) / (m - 1)) : 0.0;
      ss += var * var;
    }
    out[i] = std::sqrt(ss);
  }
  return out;
}

std::vector<StaticInterval> FindStaticIntervals(const std::vector<double>& time, const std::vector<double>& variance,
                                                double threshold, double min_interval_s) {
  std::vector<StaticInterval> out;
  const size_t n = variance.size();
  for (size_t i = 0; i < n;) {
    if (!(variance[i] < threshold)) {
      ++i;
      continue;
    }
    StaticInterval iv;
    iv.first = i;
    while (i < n && variance[i] < threshold) iv.variance = std::max(iv.variance, variance[i++]);
    iv.last = i - 1;
    iv.t_start = time[iv.first];
    iv.t_end = time[iv.last];
    if (iv.t_end - iv.t_start >= min_interval_s) out.push_back(iv);
  }
  return out;
}

void PrepareStaticDetection(const Dataset& d, const StaticSpec& spec, StaticDetection* out,
                            std::vector<double>* variance) {
  if (!d.has_time) throw DataError(d.path + ": dataset.static needs a time column 't' (seconds)");
  const bool use_g = spec.triad ? *spec.triad == Triad::kGravity : d.has_gravity;
  if (use_g ? !d.has_gravity : !d.has_magnetic)
    throw DataError(d.path + ": dataset.static.triad: the data have no " + (use_g ? "gx, gy, gz" : "bx, by, bz") +
                    " columns");
  if (d.size() < 3) throw DataError(d.path + ": dataset.static: a time series of " + std::to_string(d.size()) + " rows");
  std::vector<double> steps;
  steps.reserve(d.size() - 1);
  for (size_t i = 1; i < d.size(); ++i) {
    const double dt = d.time[i] - d.time[i - 1];
    if (!(dt > 0))
      throw DataError(d.Where(i) + ": column 't': time " + FormatG(d.time[i], 9) +
                      " does not increase (previous row " + FormatG(d.time[i - 1], 9) + ")");
    steps.push_back(dt);
  }
  out->source = d.path;
  out->triad = use_g ? Triad::kGravity : Triad::kMagnetic;
  out->rows = d.size();
  out->sample_s = Median(steps);
  out->window = std::max<size_t>(3, static_cast<size_t>(std::llround(spec.window_s / out->sample_s)) | 1);
  *variance = WindowedVarianceNorm(use_g ? d.raw_g : d.raw_b, out->window);
  out->automatic = !(spec.threshold > 0);
  if (spec.init_s > 0) {
    // The variance norm over the initial still period (as imu_tk does).
    const std::vector<double>& raw = use_g ? d.raw_g : d.raw_b;
    size_t m = 0;
    while (m < d.size() && d.time[m] - d.time[0] <= spec.init_s) ++m;
    if (m < 3) throw DataError(d.path + ": dataset.static.init_s: fewer than 3 samples in the first " + FormatG(spec.init_s, 6) + " s");
    double ss = 0;
    for (int k = 0; k < 3; ++k) {
      double mean = 0, var = 0;
      for (size_t i = 0; i < m; ++i) mean += raw[3 * i + k] / m;
      for (size_t i = 0; i < m; ++i) var += (raw[3 * i + k] - mean) * (raw[3 * i + k] - mean) / (m - 1);
      ss += var * var;
    }
    out->noise_floor = std::sqrt(ss);
  } else {
    std::vector<double> v = *variance;
    const size_t k = v.size() / 10;
    std::nth_element(v.begin(), v.begin() + k, v.end());
    out->noise_floor = v[k];
  }
  out->threshold = out->automatic ? 0 : spec.threshold;
}

Dataset StationsFromIntervals(const Dataset& d, const std::vector<StaticInterval>& intervals, bool every_sample) {
  Dataset out;
  out.path = d.path;
  out.metadata = d.metadata;
  out.has_gravity = d.has_gravity;
  out.has_magnetic = d.has_magnetic;
  out.has_temp = d.has_temp;
  out.has_time = true;
  out.has_angles = false;
  auto add = [&](size_t a, size_t b, const std::string& id) {
    const double m = static_cast<double>(b - a + 1);
    auto mean3 = [&](const std::vector<double>& v, std::vector<double>* o) {
      for (int k = 0; k < 3; ++k) {
        double s = 0;
        for (size_t i = a; i <= b; ++i) s += v[3 * i + k];
        o->push_back(s / m);
      }
    };
    auto mean1 = [&](const std::vector<double>& v, std::vector<double>* o) {
      double s = 0;
      for (size_t i = a; i <= b; ++i) s += v[i];
      o->push_back(s / m);
    };
    if (d.has_gravity) mean3(d.raw_g, &out.raw_g);
    if (d.has_magnetic) mean3(d.raw_b, &out.raw_b);
    if (d.has_temp) mean1(d.temp, &out.temp);
    mean1(d.time, &out.time);
    out.station.push_back(id);
    out.line.push_back(d.line[a]);
  };
  for (size_t k = 0; k < intervals.size(); ++k) {
    const StaticInterval& iv = intervals[k];
    if (!every_sample) {
      add(iv.first, iv.last, "I" + std::to_string(k + 1));
      continue;
    }
    for (size_t i = iv.first; i <= iv.last; ++i) add(i, i, d.station[i]);
  }
  return out;
}

std::string IntervalsCsv(const StaticDetection& d) {
  std::string out = "interval,start_s,end_s,samples,first_line,last_line,max_variance\n";
  for (size_t k = 0; k < d.intervals.size(); ++k) {
    const StaticInterval& iv = d.intervals[k];
    out += "I" + std::to_string(k + 1) + "," + FormatG(iv.t_start, 10) + "," + FormatG(iv.t_end, 10) + "," +
           std::to_string(iv.samples()) + "," + std::to_string(iv.first_line) + "," + std::to_string(iv.last_line) +
           "," + FormatG(iv.variance, 6) + "\n";
  }
  return out;
}

}  // namespace incal
