// The invariant objective's gauge (docs/invariant.md, "Gauge"): no invariant
// sees a rotation of the corrected vectors, so one coefficient per rotation
// the model can express is held, and named.
#ifndef INCAL_FIT_INVARIANT_GAUGE_H_
#define INCAL_FIT_INVARIANT_GAUGE_H_

#include "fit/fit_stages.h"

namespace incal {

// Finds the rotations of the corrected vectors (both triads together when
// the dip links them, with temperature powers) that the model can express,
// and holds one coefficient for each at its start value: the first in
// model order, of kind matrix or angle, with at least half the largest
// component. Fills r->gauge; marks setup->map.
void FixInvariantGauge(FitSetup* setup, FitResult* r);

}  // namespace incal

#endif  // INCAL_FIT_INVARIANT_GAUGE_H_
