// The two sensor triads as configs and outputs name them. (Plugins see
// them as INCAL_TRIAD_GRAVITY and INCAL_TRIAD_MAGNETIC, plugin_abi.h.)
#ifndef INCAL_DATA_TRIAD_H_
#define INCAL_DATA_TRIAD_H_

#include <string>
#include <vector>

#include "base/enum_names.h"

namespace incal {

enum class Triad { kGravity, kMagnetic };

const char* ToString(Triad v);  // gravity | magnetic
bool FromString(const std::string& s, Triad* v);
template <>
std::vector<std::string> AllStrings<Triad>();

}  // namespace incal

#endif  // INCAL_DATA_TRIAD_H_
