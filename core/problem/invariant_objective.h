// The invariant objective: magnitudes and dip, no stand angles
// (docs/invariant.md).
#ifndef INCAL_PROBLEM_INVARIANT_OBJECTIVE_H_
#define INCAL_PROBLEM_INVARIANT_OBJECTIVE_H_

#include <memory>
#include <vector>

#include "geometry/geometry.h"
#include "problem/objective.h"
#include "problem/objective_spec.h"

namespace incal {

// `invariant` (docs/models.md): per station (|G| - G)/sigma_G, (|F| - B)/sigma_B
// and, with both triads, (dip - dip_ref)/sigma_dip (radians): no stand angles.
std::unique_ptr<Objective> MakeInvariantObjective(const ReferenceField& reference, const ObjectiveSpec& spec,
                                                  bool gravity, bool magnetic, ReferenceEstimate estimate = {});

}  // namespace incal

#endif  // INCAL_PROBLEM_INVARIANT_OBJECTIVE_H_
