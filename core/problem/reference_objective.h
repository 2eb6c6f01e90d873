// The reference objective: corrected vectors against the stand's reference
// vectors (docs/models.md), and the invariant fit's start against given ones.
#ifndef INCAL_PROBLEM_REFERENCE_OBJECTIVE_H_
#define INCAL_PROBLEM_REFERENCE_OBJECTIVE_H_

#include <memory>
#include <vector>

#include "data/dataset.h"
#include "data/stand_directions.h"
#include "geometry/geometry.h"
#include "problem/objective.h"
#include "problem/objective_spec.h"

namespace incal {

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

}  // namespace incal

#endif  // INCAL_PROBLEM_REFERENCE_OBJECTIVE_H_
