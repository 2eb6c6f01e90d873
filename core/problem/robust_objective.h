// A robust loss as an objective decorator: every solver then minimises the
// robust cost as a plain least-squares problem.
#ifndef INCAL_PROBLEM_ROBUST_OBJECTIVE_H_
#define INCAL_PROBLEM_ROBUST_OBJECTIVE_H_

#include <memory>
#include <vector>

#include "problem/objective.h"
#include "problem/objective_spec.h"

namespace incal {

// A robust loss rho(s) on the squared norm s = |f|^2 of each station's
// residual block f of a group (Ceres' conventions: rho(s) ~ s for small s):
//   huber:  rho = s (s <= a^2), 2 a sqrt(s) - a^2 otherwise
//   cauchy: rho = a^2 log(1 + s / a^2)
// The block is replaced by r = w f with w = sqrt(rho(s) / s), so 1/2 |r|^2
// is exactly the robust cost 1/2 rho(s), and its exact Jacobian
//   dr/dx = w [I + (s rho'(s) / rho(s) - 1) f f^T / s] df/dx
// is delivered. Every solver then minimises the same robust objective as a
// plain least-squares problem (no solver-specific loss handling).
// scale_per_group: a for each residual group, in that group's residual units.
std::unique_ptr<Objective> MakeRobustObjective(const Objective& base, const LossSpec& loss,
                                               std::vector<double> scale_per_group);

}  // namespace incal

#endif  // INCAL_PROBLEM_ROBUST_OBJECTIVE_H_
