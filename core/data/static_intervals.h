// Time series -> stations (`dataset.static`, docs/formats.md): intervals in
// which the tool stood still, found by the windowed variance of one triad's
// readings against a threshold, each becoming a station (its mean, or every
// sample).
#ifndef INCAL_STATIC_INTERVALS_H_
#define INCAL_STATIC_INTERVALS_H_

#include <optional>
#include <string>
#include <vector>

#include "data/dataset.h"
#include "data/triad.h"

namespace incal {

struct StaticSpec {
  bool enabled = false;
  double window_s = 1.0;        // variance window, centred on each sample
  double threshold = 0;         // variance norm, raw units squared; <= 0: automatic
  std::vector<double> multipliers = {2, 3, 4, 5, 6, 7, 8, 9, 10};  // automatic: candidates x the noise floor
  double init_s = 0;            // automatic: noise floor from the first init_s seconds (0: 10th percentile)
  double min_interval_s = 1.0;  // shorter still periods are not stations
  size_t min_intervals = 12;    // fewer is an error
  bool every_sample = false;    // samples: all (each sample a station) instead of means
  std::optional<Triad> triad;   // whose variance; empty: the accelerometer when present
  // The rate triad's time-series fit (docs/gyroscopes.md): its bias from
  // the mean over the first init_s seconds (imu_tk's choice), or fitted;
  // and the longest motion between two still intervals it integrates.
  bool rate_bias_fitted = false;  // rate_bias: initial_period | fitted
  double max_motion_s = 60;
};

struct StaticInterval {
  size_t first = 0, last = 0;  // rows of the time series (0-based, inclusive)
  size_t first_line = 0, last_line = 0;  // in the file
  double t_start = 0, t_end = 0;
  double variance = 0;  // largest windowed variance norm inside
  size_t samples() const { return last - first + 1; }
};

struct StaticCandidate {
  double multiplier = 0, threshold = 0;
  size_t intervals = 0;
  double cost_per_residual = 0;  // 2 cost / (residuals - free coefficients); < 0: not fitted
  std::string note;              // why it was not fitted
};

struct StaticDetection {
  std::string source;   // the time series' path
  Triad triad = Triad::kGravity;
  size_t rows = 0;      // samples in the series
  size_t window = 0;    // samples per window (odd)
  double sample_s = 0;  // median sample interval
  double noise_floor = 0;  // variance norm the automatic threshold scales
  double threshold = 0;    // the one used
  bool automatic = false;
  double seconds = 0;   // time spent detecting (all candidates)
  std::vector<StaticInterval> intervals;
  std::vector<StaticCandidate> candidates;  // automatic threshold only
};

// Windowed variance norm sqrt(vx^2 + vy^2 + vz^2) per sample, window of
// `window` samples centred on it (shortened at the ends).
std::vector<double> WindowedVarianceNorm(const std::vector<double>& xyz, size_t window);

// Maximal runs with variance norm < threshold lasting >= min_interval_s.
std::vector<StaticInterval> FindStaticIntervals(const std::vector<double>& time, const std::vector<double>& variance,
                                                double threshold, double min_interval_s);

// Window length in samples for `spec` and the series' median step; the
// noise floor for the automatic threshold. Throws DataError naming the file
// for a series without a usable time column.
void PrepareStaticDetection(const Dataset& series, const StaticSpec& spec, StaticDetection* out,
                            std::vector<double>* variance);

// The stations of `intervals`: means (or every sample) of each triad, the
// temperature and the time; ids "I1", "I2", ... (or the row's id).
Dataset StationsFromIntervals(const Dataset& series, const std::vector<StaticInterval>& intervals, bool every_sample);

// intervals.csv: interval,start_s,end_s,samples,first_line,last_line,max_variance
std::string IntervalsCsv(const StaticDetection& d);

}  // namespace incal

#endif  // INCAL_STATIC_INTERVALS_H_
