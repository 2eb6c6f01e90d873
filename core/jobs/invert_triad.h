// Raw readings a model maps onto given corrected vectors: what the
// simulators write as data (simulate's stands, the tumbles of a time series).
#ifndef INCAL_JOBS_INVERT_TRIAD_H_
#define INCAL_JOBS_INVERT_TRIAD_H_

#include <string>
#include <vector>

#include "plugin_host/model.h"

namespace incal {

// Raw readings r with model(r) = target for one triad (INCAL_TRIAD_...),
// per station: p holds one coefficient vector per station (stride = the
// model's count). raw_per_unit starts Newton's method. ConfigError naming
// `where` when the truth cannot be inverted.
void InvertTriad(const Model& m, const std::vector<double>& p, int triad, const std::vector<double>& target,
                 double raw_per_unit, const std::string& where, std::vector<double>* raw);

}  // namespace incal

#endif  // INCAL_JOBS_INVERT_TRIAD_H_
