// Checks that catch data that would fit "successfully" and be wrong: stand
// angles out of range, a reading far off its triad's norm (a misread
// value), and triads that do not point where the stand angles say they
// should (gravity and magnetometer columns swapped, a wrong axis map). Run
// before a reference fit; each names the place and what looks wrong
// (DataError, exit 3).
#ifndef INCAL_PLAUSIBILITY_H_
#define INCAL_PLAUSIBILITY_H_

#include "data/dataset.h"
#include "data/stand_directions.h"
#include "geometry/geometry.h"

namespace incal {

struct PlausibilityLimits {
  double norm_factor = 2.0;       // a station's raw norm within [median / f, median * f]
  double direction_deg = 20.0;    // median angle between a raw triad and its reference vector
};

// The per-station work on `threads` threads; the same result on any number.
// `directions`: the stations' AllStandDirections (down and north), if the
// caller has them; computed here otherwise.
void CheckStandData(const Dataset& data, const ReferenceField& ref, bool gravity, bool magnetic,
                    const PlausibilityLimits& limits = {}, int threads = 1,
                    const StandDirectionArrays* directions = nullptr);

}  // namespace incal

#endif  // INCAL_PLAUSIBILITY_H_
