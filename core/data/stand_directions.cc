#include "data/stand_directions.h"

#include "base/parallel_for.h"
#include "geometry/geometry.h"

namespace incal {

StandDirectionArrays AllStandDirections(const Dataset& data, double declination_deg, bool down, bool north,
                                        int threads) {
  const size_t n = data.size();
  StandDirectionArrays out;  // exactly sized: these are among the largest arrays of a fit
  out.down.resize(down ? 3 * n : 0);
  out.north.resize(north ? 3 * n : 0);
  ParallelForChunks(threads, n, 8192, [&](size_t, size_t first, size_t last) {
    for (size_t s = first; s < last; ++s) {
      const StandDirections t = Directions(data.angles[s], declination_deg);
      for (int k = 0; k < 3; ++k) {
        if (down) out.down[3 * s + k] = t.down[k];
        if (north) out.north[3 * s + k] = t.north[k];
      }
    }
  });
  return out;
}

}  // namespace incal
