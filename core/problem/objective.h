// The objective: what residuals a fit minimises, built from a model's
// corrected outputs. It is its own seam so that a new objective (the
// reference-free invariant one) needs no change to models or solvers.
#ifndef INCAL_OBJECTIVE_H_
#define INCAL_OBJECTIVE_H_

#include <memory>
#include <string>
#include <vector>

#include "data/dataset.h"
#include "data/stand_directions.h"
#include "geometry/geometry.h"
#include "problem/objective_spec.h"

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
// compact Jacobians (3n x columns of that triad, row-major; may be null),
// pointing into the problem's scratch space for the one evaluation.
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

}  // namespace incal

#endif  // INCAL_OBJECTIVE_H_
