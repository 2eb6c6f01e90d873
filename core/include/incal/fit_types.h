// The small enumerations of a fit, each with its string form both ways (the
// form configs, reports and messages use).
#ifndef INCAL_FIT_TYPES_H_
#define INCAL_FIT_TYPES_H_

#include <string>
#include <vector>

namespace incal {

enum class FitStatus { kConverged, kNotConverged, kFailed };
enum class Strategy { kJoint, kStepwise };
enum class LossKind { kNone, kHuber, kCauchy };
enum class ObjectiveKind { kReference, kInvariant };

const char* ToString(FitStatus v);  // converged | not_converged | failed
const char* ToString(Strategy v);   // joint | stepwise
const char* ToString(LossKind v);   // none | huber | cauchy
const char* ToString(ObjectiveKind v);  // reference | invariant

// From the string form; false (and *v unchanged) for anything else.
bool FromString(const std::string& s, FitStatus* v);
bool FromString(const std::string& s, Strategy* v);
bool FromString(const std::string& s, LossKind* v);
bool FromString(const std::string& s, ObjectiveKind* v);

// Every string form of an enumeration, for messages and suggestions.
template <class E>
std::vector<std::string> AllStrings();

}  // namespace incal

#endif  // INCAL_FIT_TYPES_H_
