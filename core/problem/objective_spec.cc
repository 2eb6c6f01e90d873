#include "problem/objective_spec.h"

namespace incal {
namespace {

constexpr EnumName<LossKind> kLossNames[] = {
    {LossKind::kNone, "none"}, {LossKind::kHuber, "huber"}, {LossKind::kCauchy, "cauchy"}};
constexpr EnumName<ObjectiveKind> kObjectiveNames[] = {{ObjectiveKind::kReference, "reference"},
                                                       {ObjectiveKind::kInvariant, "invariant"}};

}  // namespace

const char* ToString(LossKind v) { return NameOf(kLossNames, v); }
const char* ToString(ObjectiveKind v) { return NameOf(kObjectiveNames, v); }
bool FromString(const std::string& s, LossKind* v) { return ValueOf(kLossNames, s, v); }
bool FromString(const std::string& s, ObjectiveKind* v) { return ValueOf(kObjectiveNames, s, v); }
template <>
std::vector<std::string> AllStrings<LossKind>() { return NamesOf(kLossNames); }
template <>
std::vector<std::string> AllStrings<ObjectiveKind>() { return NamesOf(kObjectiveNames); }

}  // namespace incal
