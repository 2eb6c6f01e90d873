// What the objective section of a fit config says (docs/formats.md,
// `objective.*`): which objective, its residual scales, a robust loss, and
// which reference quantities are fitted too.
#ifndef INCAL_PROBLEM_OBJECTIVE_SPEC_H_
#define INCAL_PROBLEM_OBJECTIVE_SPEC_H_

#include <string>

#include "base/enum_names.h"

namespace incal {

enum class LossKind { kNone, kHuber, kCauchy };
enum class ObjectiveKind { kReference, kInvariant };

const char* ToString(LossKind v);       // none | huber | cauchy
const char* ToString(ObjectiveKind v);  // reference | invariant
// From the string form; false (and *v unchanged) for anything else.
bool FromString(const std::string& s, LossKind* v);
bool FromString(const std::string& s, ObjectiveKind* v);

// `objective.loss`: a robust loss on each station's residual block of a
// group, with its scale in multiples of that group's noise level.
struct LossSpec {
  LossKind kind = LossKind::kNone;
  double scale = 3.0;
};

// objective.estimate: which reference quantities are fitted as coefficients.
struct ReferenceEstimate {
  bool gravity = false, field = false, dip = false;
  bool any() const { return gravity || field || dip; }
};

struct ObjectiveSpec {
  ObjectiveKind kind = ObjectiveKind::kReference;
  LossSpec loss;
  // Residual scales in the reference's units; <= 0 means the default
  // (the reference total itself, so residuals are relative).
  double sigma_gravity = 0.0;
  double sigma_magnetic = 0.0;
  // The invariant objective's dip residual scale, degrees; <= 0: one radian
  // (so a dip residual weighs like a relative magnitude residual).
  double sigma_dip_deg = 0.0;
  ReferenceEstimate estimate;
};

}  // namespace incal

#endif  // INCAL_PROBLEM_OBJECTIVE_SPEC_H_
