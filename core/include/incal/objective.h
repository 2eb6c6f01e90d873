// The objective: what residuals a fit minimises, built from a model's
// corrected outputs. It is its own seam so that a new objective (the
// reference-free invariant one) needs no change to models or solvers.
#ifndef INCAL_OBJECTIVE_H_
#define INCAL_OBJECTIVE_H_

#include <memory>
#include <string>
#include <vector>

#include "incal/dataset.h"
#include "incal/fit_config.h"

namespace incal {

// One group of residuals (gravity, magnetic, dip): its noise level is
// estimated separately when computing parameter sigmas.
struct ResidualGroup {
  std::string name;      // "gravity", "magnetic"
  uint32_t triads = 0;   // INCAL_TRIAD_BIT set its residuals depend on
  int rows_per_station = 0;
  double sigma = 1.0;    // residual = physical / sigma (in the reference's units)
};

// Model outputs for a batch of n stations: corrected vectors (n x 3) and
// compact Jacobians (3n x columns of that triad, row-major; may be null).
struct ModelBatch {
  size_t n = 0;
  const double* out_g = nullptr;
  const double* out_b = nullptr;
  const double* jac_g = nullptr;
  const double* jac_b = nullptr;
  size_t cols_g = 0, cols_b = 0;
};

class Objective {
 public:
  virtual ~Objective() = default;
  virtual std::string name() const = 0;
  virtual const std::vector<ResidualGroup>& groups() const = 0;
  // For group k and the n stations listed in `stations` (dataset indices),
  // writes residuals r (n * rows) and, when jac is not null, their Jacobian
  // (n * rows x columns of the group's triads, gravity columns first).
  virtual void Evaluate(size_t group, const size_t* stations, const ModelBatch& batch, double* r,
                        double* jac) const = 0;
};

// `reference` (docs/models.md): [(G - g_ref)/sigma_G ; (F - b_ref)/sigma_B] per
// station, with g_ref, b_ref from the stand angles and the reference field.
std::unique_ptr<Objective> MakeReferenceObjective(const Dataset& data, const ReferenceField& reference,
                                                  const ObjectiveSpec& spec, bool gravity, bool magnetic);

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

#endif  // INCAL_OBJECTIVE_H_
