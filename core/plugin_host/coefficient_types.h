// What a coefficient is, as outputs name it: its group (which triad it
// corrects, or their alignment) and kind, from the plugin's C enumerations
// (plugin_abi.h), plus the reference totals objective.estimate fits.
#ifndef INCAL_COEFFICIENT_TYPES_H_
#define INCAL_COEFFICIENT_TYPES_H_

#include <string>

#include "base/enum_names.h"

namespace incal {

enum class CoefficientGroup { kGravity, kMagnetic, kAlignment, kOther, kReference, kRate };
enum class CoefficientKind { kScale, kBias, kAngle, kNonlinear, kMatrix, kOther, kReference };

// From incal_group / incal_coefficient_kind; any other value is kOther.
CoefficientGroup GroupOf(int abi_group);
CoefficientKind KindOf(int abi_kind);

const char* ToString(CoefficientGroup v);  // gravity | magnetic | alignment | other | reference | rate
const char* ToString(CoefficientKind v);   // scale | bias | angle | nonlinear | matrix | other | reference
bool FromString(const std::string& s, CoefficientGroup* v);
bool FromString(const std::string& s, CoefficientKind* v);

// A triad's name in files (incal_triad): gravity | magnetic | rate.
const char* AbiTriadName(int triad);

// The names of the C values, as above.
inline const char* GroupName(int abi_group) { return ToString(GroupOf(abi_group)); }
inline const char* KindName(int abi_kind) { return ToString(KindOf(abi_kind)); }

}  // namespace incal

#endif  // INCAL_COEFFICIENT_TYPES_H_
