// The stand's unit directions at every station of a dataset, in the tool
// frame: down, and the horizontal direction of magnetic north (3 doubles a
// station each). A fit computes them once (three sines and cosines a
// station) for its checks and its reference objective, which keeps them.
#ifndef INCAL_STAND_DIRECTIONS_H_
#define INCAL_STAND_DIRECTIONS_H_

#include <vector>

#include "data/dataset.h"

namespace incal {

struct StandDirectionArrays {
  std::vector<double> down, north;  // empty when not asked for
};

// Directions(data.angles[s], declination_deg) for every station, on
// `threads` threads.
StandDirectionArrays AllStandDirections(const Dataset& data, double declination_deg, bool down, bool north,
                                        int threads = 1);

}  // namespace incal

#endif  // INCAL_STAND_DIRECTIONS_H_
