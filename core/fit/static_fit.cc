// dataset.static: a time series becomes stations (its still intervals)
// before the fit. The automatic threshold tries each candidate and keeps the
// one whose fit has the lowest cost per degree of freedom: a total cost
// would favour the threshold that finds the fewest residuals.
#include "fit/static_fit.h"

#include <chrono>
#include <limits>

#include "base/errors.h"
#include "base/number_text.h"
#include "fit/rate_series_fit.h"

namespace incal {
namespace {

std::string TooFew(const StaticDetection& det, const StaticSpec& spec, size_t found, double threshold) {
  return det.source + ": dataset.static: found " + std::to_string(found) + " still interval(s) of at least " +
         FormatG(spec.min_interval_s, 6) + " s (window " + std::to_string(det.window) + " samples, threshold " +
         FormatG(threshold, 6) + "); at least " + std::to_string(spec.min_intervals) +
         " are needed (dataset.static.min_intervals)";
}

// The intervals at a threshold, and a fit of the stations they make.
class IntervalFits {
 public:
  IntervalFits(const FitConfig& config, const PluginRegistry& plugins, const Dataset& series,
               const std::vector<double>& variance)
      : config_(config), plugins_(plugins), series_(series), variance_(variance) {}
  std::vector<StaticInterval> At(double threshold) const {
    const StaticSpec& spec = config_.static_intervals;
    std::vector<StaticInterval> iv = FindStaticIntervals(series_.time, variance_, threshold, spec.min_interval_s);
    for (auto& i : iv) i.first_line = series_.line[i.first], i.last_line = series_.line[i.last];
    return iv;
  }
  FitResult Fit(const std::vector<StaticInterval>& iv) const {
    return incal::Fit(config_, plugins_,
                      std::make_shared<Dataset>(StationsFromIntervals(series_, iv, config_.static_intervals.every_sample)));
  }

 private:
  // The caller's, alive for the whole time-series fit.
  const FitConfig& config_;
  const PluginRegistry& plugins_;
  const Dataset& series_;
  const std::vector<double>& variance_;
};

// Automatic threshold: the candidate multiplier whose fit has the lowest
// cost per degree of freedom; each candidate is recorded in *det.
FitResult FitBestThreshold(const IntervalFits& fits, const StaticSpec& spec, StaticDetection* det) {
  FitResult best;
  double best_cost = std::numeric_limits<double>::infinity();
  size_t most = 0;
  for (double m : spec.multipliers) {
    StaticCandidate c;
    c.multiplier = m;
    c.threshold = m * det->noise_floor;
    c.cost_per_residual = -1;
    std::vector<StaticInterval> iv = fits.At(c.threshold);
    c.intervals = iv.size();
    most = std::max(most, iv.size());
    if (iv.size() < spec.min_intervals) {
      c.note = "fewer than min_intervals";
      det->candidates.push_back(c);
      continue;
    }
    try {
      FitResult r = fits.Fit(iv);
      size_t rows = 0;
      for (const auto& g : r.prepared.residual_groups) rows += g.rows_per_station;
      const double dof =
          static_cast<double>(rows * r.prepared.fit_stations) - static_cast<double>(r.assessment.free_names.size());
      if (r.status != FitStatus::kConverged || !(dof > 0)) {
        c.note = std::string("fit ") + ToString(r.status) + ": " + r.status_message;
      } else {
        c.cost_per_residual = 2 * r.solve.cost_final / dof;
        if (c.cost_per_residual < best_cost) {
          best_cost = c.cost_per_residual;
          det->threshold = c.threshold;
          det->intervals = iv;
          best = std::move(r);
        }
      }
    } catch (const Error& e) {
      c.note = e.what();
    }
    det->candidates.push_back(c);
  }
  if (!(best_cost < std::numeric_limits<double>::infinity())) {
    std::string why;
    for (const auto& c : det->candidates)
      why += "\n  x" + FormatG(c.multiplier, 4) + ": " + std::to_string(c.intervals) + " intervals" +
             (c.note.empty() ? "" : ", " + c.note);
    if (most < spec.min_intervals)
      throw DataError(TooFew(*det, spec, most, det->noise_floor * spec.multipliers.back()) +
                      "; no candidate threshold found enough:" + why);
    throw DataError(det->source + ": dataset.static: no candidate threshold gave a converged fit:" + why);
  }
  return best;
}

}  // namespace

FitResult FitTimeSeries(const FitConfig& config, const PluginRegistry& plugins, const Dataset& series) {
  const auto t0 = std::chrono::steady_clock::now();
  const StaticSpec& spec = config.static_intervals;
  auto det = std::make_shared<StaticDetection>();
  std::vector<double> variance;
  PrepareStaticDetection(series, spec, det.get(), &variance);
  const IntervalFits fits(config, plugins, series, variance);
  FitResult best;
  if (!det->automatic) {
    det->intervals = fits.At(spec.threshold);
    if (det->intervals.size() < spec.min_intervals)
      throw DataError(TooFew(*det, spec, det->intervals.size(), spec.threshold));
    best = fits.Fit(det->intervals);
  } else {
    best = FitBestThreshold(fits, spec, det.get());
  }
  FitRateSeries(config, plugins, series, det->intervals, &best);
  det->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  best.static_detection = det;
  best.time_total_ms = 1e3 * det->seconds;
  return best;
}

}  // namespace incal
