#include "plugin_host/coefficient_types.h"

#include "incal/plugin_abi.h"

namespace incal {
namespace {

constexpr EnumName<CoefficientGroup> kGroupNames[] = {{CoefficientGroup::kGravity, "gravity"},
                                                      {CoefficientGroup::kMagnetic, "magnetic"},
                                                      {CoefficientGroup::kAlignment, "alignment"},
                                                      {CoefficientGroup::kOther, "other"},
                                                      {CoefficientGroup::kReference, "reference"},
                                                      {CoefficientGroup::kRate, "rate"}};
constexpr EnumName<CoefficientKind> kKindNames[] = {
    {CoefficientKind::kScale, "scale"},         {CoefficientKind::kBias, "bias"},   {CoefficientKind::kAngle, "angle"},
    {CoefficientKind::kNonlinear, "nonlinear"}, {CoefficientKind::kMatrix, "matrix"}, {CoefficientKind::kOther, "other"},
    {CoefficientKind::kReference, "reference"}};

}  // namespace

CoefficientGroup GroupOf(int abi_group) {
  switch (abi_group) {
    case INCAL_GROUP_GRAVITY: return CoefficientGroup::kGravity;
    case INCAL_GROUP_MAGNETIC: return CoefficientGroup::kMagnetic;
    case INCAL_GROUP_ALIGNMENT: return CoefficientGroup::kAlignment;
    case INCAL_GROUP_RATE: return CoefficientGroup::kRate;
    default: return CoefficientGroup::kOther;
  }
}

CoefficientKind KindOf(int abi_kind) {
  switch (abi_kind) {
    case INCAL_KIND_SCALE: return CoefficientKind::kScale;
    case INCAL_KIND_BIAS: return CoefficientKind::kBias;
    case INCAL_KIND_ANGLE: return CoefficientKind::kAngle;
    case INCAL_KIND_NONLINEAR: return CoefficientKind::kNonlinear;
    case INCAL_KIND_MATRIX: return CoefficientKind::kMatrix;
    default: return CoefficientKind::kOther;
  }
}

const char* AbiTriadName(int triad) {
  return triad == INCAL_TRIAD_GRAVITY ? "gravity" : triad == INCAL_TRIAD_MAGNETIC ? "magnetic" : "rate";
}

const char* ToString(CoefficientGroup v) { return NameOf(kGroupNames, v); }
const char* ToString(CoefficientKind v) { return NameOf(kKindNames, v); }
bool FromString(const std::string& s, CoefficientGroup* v) { return ValueOf(kGroupNames, s, v); }
bool FromString(const std::string& s, CoefficientKind* v) { return ValueOf(kKindNames, s, v); }
template <>
std::vector<std::string> AllStrings<CoefficientGroup>() { return NamesOf(kGroupNames); }
template <>
std::vector<std::string> AllStrings<CoefficientKind>() { return NamesOf(kKindNames); }

}  // namespace incal
