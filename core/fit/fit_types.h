// The small enumerations of a fit, each with its string form both ways (the
// form configs, reports and messages use; base/enum_names.h).
#ifndef INCAL_FIT_FIT_TYPES_H_
#define INCAL_FIT_FIT_TYPES_H_

#include <string>

#include "base/enum_names.h"
#include "problem/objective_spec.h"

namespace incal {

enum class FitStatus { kConverged, kNotConverged, kFailed };
enum class Strategy { kJoint, kStepwise };

const char* ToString(FitStatus v);  // converged | not_converged | failed
const char* ToString(Strategy v);   // joint | stepwise
// From the string form; false (and *v unchanged) for anything else.
bool FromString(const std::string& s, FitStatus* v);
bool FromString(const std::string& s, Strategy* v);

}  // namespace incal

#endif  // INCAL_FIT_FIT_TYPES_H_
