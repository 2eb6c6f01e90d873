// The rotation a rate gyro's samples describe (issue 27: the time-series
// calibration compares the rotation over each motion between two still
// intervals with the turn of gravity it caused).
//
// Body rates w(t) (rad/s, tool axes) give the attitude q(t) of the tool
// relative to where it was at the first sample by dq/dt = q (x) (0, w) / 2.
// Each step between samples is the classical 4th-order Runge-Kutta step on
// that equation, q renormalised after it. The step's midpoint rate is the
// cubic through the four nearest samples (Lagrange, on their own times, so
// jitter is allowed for): the mean of the two ends, as imu_tk takes it, is
// off by w'' dt^2 / 8 there, which makes the whole integration 2nd order.
// With the cubic the error over a motion falls as the step to the 4th power
// (tests/rate_integration_test.cc checks the order on a motion whose
// attitude is known in closed form).
#ifndef INCAL_GEOMETRY_RATE_INTEGRATION_H_
#define INCAL_GEOMETRY_RATE_INTEGRATION_H_

#include <cstddef>
#include <vector>

#include <Eigen/Geometry>

namespace incal {

// The attitude after samples first..last of `t` (s) and `w` (3 per sample,
// rad/s): the rotation taking vectors in tool axes at sample `last` to tool
// axes at sample `first`. A vector fixed in space (gravity) measured at
// `first` as v0 is measured at `last` as q.conjugate() * v0.
Eigen::Quaterniond IntegrateRates(const double* t, const double* w, size_t first, size_t last);

// A vector fixed in space, read as v0 at sample `first`, as read at sample
// `last`: q.conjugate() * v0 with q = IntegrateRates(t, w, first, last).
// With `jacobian`, also its derivative by every sample's rate, by reverse
// accumulation through the steps (the cost of one more integration):
// (*jacobian)[9 (s - first) + 3 r + c] = d out_r / d w_{s, c}, s in [first, last].
Eigen::Vector3d TurnedVector(const double* t, const double* w, size_t first, size_t last, const Eigen::Vector3d& v0,
                             std::vector<double>* jacobian = nullptr);

// One Runge-Kutta step of length dt from q with rates w0, wm and w1 at its
// start, midpoint and end.
Eigen::Quaterniond RateStep(const Eigen::Quaterniond& q, const Eigen::Vector3d& w0, const Eigen::Vector3d& wm,
                            const Eigen::Vector3d& w1, double dt);

}  // namespace incal

#endif  // INCAL_GEOMETRY_RATE_INTEGRATION_H_
