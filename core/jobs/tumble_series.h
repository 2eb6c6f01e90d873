// A simulated tumble (issue 27): a tool held still in a sequence of poses,
// turned from one to the next about a fixed axis with a smooth rate
// profile, sampled at a fixed rate with noise: the time series
// dataset.static and the rate triad's fit take (docs/gyroscopes.md).
#ifndef INCAL_JOBS_TUMBLE_SERIES_H_
#define INCAL_JOBS_TUMBLE_SERIES_H_

#include <random>
#include <string>
#include <vector>

#include "data/dataset.h"
#include "plugin_host/model.h"

namespace incal {

struct TumbleSpec {
  size_t poses = 30;          // still poses after the first
  double rate_hz = 100;
  double init_s = 50;         // the first still period (the gyro bias's)
  double still_s = 3;         // each later pose
  double motion_s = 4;        // each turn
  double turn_min_deg = 45, turn_max_deg = 135;  // each turn's angle, uniform
  double gravity = 9.80665;   // |G|, in the reference's unit
  double noise_g = 0.01;      // per sample, per axis, in the gravity unit
  double noise_w = 1e-3;      // per sample, per axis, rad/s
  double raw_per_unit_g = 400, raw_per_unit_w = 4800;  // Newton's start of the inversion
};

// The series at coefficients `truth` (the model's full vector; the model
// corrects the gravity and rate triads): t, raw_g, raw_w, one row per
// sample. The turn about a fixed body axis a by angle phi follows
// phi (1 - cos(pi t / T)) / 2, so the body rate is a phi pi/(2T) sin(pi t/T):
// zero at both ends, as a hand's turn. The specific force is gravity only
// (the turn is about the sensor). ConfigError (naming `where`) when the
// truth cannot be inverted.
Dataset SimulateTumble(const Model& model, const std::vector<double>& truth, const TumbleSpec& spec,
                       std::mt19937_64& rng, const std::string& where);

// The series as a CSV: t, gx, gy, gz, wx, wy, wz (raw readings, 15 digits).
std::string TumbleCsv(const Dataset& d);

}  // namespace incal

#endif  // INCAL_JOBS_TUMBLE_SERIES_H_
