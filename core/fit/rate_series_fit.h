// The rate triad of a time series (dataset.static with wx wy wz): after the
// accelerometer's fit on the still intervals, the gyro's coefficients are
// fitted so that the rates integrated over each motion turn one interval's
// gravity direction onto the next one's (docs/gyroscopes.md).
#ifndef INCAL_FIT_RATE_SERIES_FIT_H_
#define INCAL_FIT_RATE_SERIES_FIT_H_

#include <string>
#include <vector>

#include "data/dataset.h"
#include "data/static_intervals.h"
#include "fit/fit.h"
#include "fit/fit_config.h"
#include "plugin_host/plugin_registry.h"

namespace incal {

// What the stage found: one row per motion between two still intervals,
// and the fit's figures.
struct RateMotionReport {
  size_t from_interval = 0;           // 1-based, as intervals.csv numbers them
  size_t first_line = 0, last_line = 0;  // in the file: last still sample, first still sample
  double duration_s = 0;
  double turn_deg = 0;          // angle between the two gravity directions
  double residual_before_deg = 0, residual_deg = 0;  // end-of-motion gravity-direction error
};

struct RateSeriesResult {
  std::string bias;                 // "initial_period" or "fitted"
  double bias_period_s = 0;         // initial_period: the mean is over [t0, t0 + this]
  size_t bias_samples = 0;
  double start_scale = 0;           // the uniform scale the solve started from (rad/s per raw unit)
  std::string solver_message;
  int iterations = 0;
  double cost_initial = 0, cost_final = 0;  // 1/2 sum |r|^2 at the start and the end
  double rms_before_deg = 0, rms_deg = 0;   // over the motions
  // At rest |W| should be Earth's rate (15.04 deg/h): the RMS over the
  // still intervals of |mean W| - Omega, deg/h (a MEMS gyro's bias
  // stability is far above it; a survey gyro's below).
  double rest_rms_deg_h = 0;
  double noise = 0;                 // residual per component, sqrt(2 cost / (2 M - p)): two per motion
  double seconds = 0;               // the whole stage
  std::vector<RateMotionReport> motions;
};

// Fits the rate triad of `series` into *r, the accelerometer fit of its
// still intervals `intervals`: the rate coefficients get their values and
// sigmas, r->rate_series the motions, and r->status the stage's verdict
// when it is worse. Does nothing when the model has no rate triad or the
// series no rates. Throws DataError naming the rows or key for a motion
// the integrator cannot follow, ConfigError for too few motions.
void FitRateSeries(const FitConfig& config, const PluginRegistry& plugins, const Dataset& series,
                   const std::vector<StaticInterval>& intervals, FitResult* r);

}  // namespace incal

#endif  // INCAL_FIT_RATE_SERIES_FIT_H_
