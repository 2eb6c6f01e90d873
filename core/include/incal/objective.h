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
#include "incal/stand_directions.h"

namespace incal {

// One group of residuals (gravity, magnetic, dip): its noise level is
// estimated separately when computing parameter sigmas.
struct ResidualGroup {
  std::string name;      // "gravity", "magnetic", "dip"
  uint32_t triads = 0;   // INCAL_TRIAD_BIT set its residuals depend on
  int rows_per_station = 0;
  double sigma = 1.0;    // residual = physical / sigma (in the reference's units)
  // The objective's own coefficients (reference_parameters()) its residuals
  // depend on; their Jacobian columns follow the model's.
  std::vector<size_t> reference_columns;
};

// A coefficient of the objective itself: the reference field estimated
// with the calibration (`objective.estimate`). It follows the model's
// coefficients in the fitted vector.
struct ReferenceParameter {
  std::string name;  // G_ref, B_ref, dip_ref
  std::string unit;
  double value = 0;  // the starting (configured) value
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
  const double* reference = nullptr;  // current values of the objective's reference parameters
};

class Objective {
 public:
  virtual ~Objective() = default;
  virtual std::string name() const = 0;
  virtual const std::vector<ResidualGroup>& groups() const = 0;
  virtual const std::vector<ReferenceParameter>& reference_parameters() const { return no_parameters_; }
  // For group k and the n stations listed in `stations` (dataset indices),
  // writes residuals r (n * rows) and, when jac is not null, their Jacobian
  // (n * rows x columns of the group's triads, gravity columns first, then
  // the group's reference_columns).
  virtual void Evaluate(size_t group, const size_t* stations, const ModelBatch& batch, double* r,
                        double* jac) const = 0;

 private:
  std::vector<ReferenceParameter> no_parameters_;  // never changed
};

// Columns of group k's compact Jacobian for a batch.
size_t GroupColumns(const ResidualGroup& group, const ModelBatch& batch);

// `reference` (docs/models.md): [(G - g_ref)/sigma_G ; (F - b_ref)/sigma_B] per
// station, with g_ref, b_ref from the stand angles and the reference field.
// With `estimate`, G_ref (g_ref = G_ref u), B_ref and dip_ref (b_ref = B_ref
// (cos dip n + sin dip d), u, n, d the stand's down and north-horizontal
// directions in the tool frame) are coefficients too. The stations'
// directions are computed on `threads` threads, or taken from `directions`
// (AllStandDirections with down and north, moved from).
std::unique_ptr<Objective> MakeReferenceObjective(const Dataset& data, const ReferenceField& reference,
                                                  const ObjectiveSpec& spec, bool gravity, bool magnetic,
                                                  ReferenceEstimate estimate = {}, int threads = 1,
                                                  StandDirectionArrays* directions = nullptr);
// Residuals (V - target)/sigma to given vectors per station (3 per dataset
// station, either may be empty): the invariant fit's start.
std::unique_ptr<Objective> MakeTargetObjective(std::vector<double> gravity_targets, std::vector<double> magnetic_targets,
                                               double sigma_gravity, double sigma_magnetic);

// `invariant` (docs/models.md): per station (|G| - G)/sigma_G, (|F| - B)/sigma_B
// and, with both triads, (dip - dip_ref)/sigma_dip (radians): no stand angles.
std::unique_ptr<Objective> MakeInvariantObjective(const ReferenceField& reference, const ObjectiveSpec& spec,
                                                  bool gravity, bool magnetic, ReferenceEstimate estimate = {});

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
