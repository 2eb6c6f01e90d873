// Where the invariant (reference-free) fit starts (docs/models.md,
// "Invariant objective"): raw readings may be far from the corrected units
// (counts with a mid-scale offset), too far for Gauss-Newton from the
// uniform scale.
#ifndef INCAL_FIT_INVARIANT_START_H_
#define INCAL_FIT_INVARIANT_START_H_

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

}  // namespace incal

#endif  // INCAL_FIT_INVARIANT_START_H_
