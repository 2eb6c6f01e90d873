// What the invariant (reference-free) objective needs beyond the objective
// itself (docs/models.md, "Invariant objective"): a starting point, since
// raw readings may be far from the corrected units (counts with a mid-scale
// offset), and a fixed gauge, since no invariant sees a rotation of the
// corrected vectors.
#ifndef INCAL_INVARIANT_FIT_H_
#define INCAL_INVARIANT_FIT_H_

#include <string>
#include <vector>

#include "fit/fit_stages.h"

namespace incal {

// The full coefficient vector to start from: per fitted triad, an ellipsoid
// (or, with too little attitude coverage, a sphere) fitted to the raw
// readings of the fit stations gives a centre c and a lower-triangular M
// with |M (r - c)| = the reference total; the model is then fitted to the
// vectors M (r - c) like to a reference. *how says which ("ellipsoid",
// "sphere"); on failure it is the uniform scale r->initial.
std::vector<double> InvariantStart(const FitSetup& setup, const FitResult& r, std::string* how);

// Finds the rotations of the corrected vectors (both triads together when
// the dip links them, with temperature powers) that the model can express,
// and holds one coefficient for each at its start value: the first in
// model order, of kind matrix or angle, with at least half the largest
// component. Fills r->gauge; marks setup->map.
void FixInvariantGauge(FitSetup* setup, FitResult* r);

}  // namespace incal

#endif  // INCAL_INVARIANT_FIT_H_
