#include "fit/fit_types.h"

namespace incal {
namespace {

constexpr EnumName<FitStatus> kStatusNames[] = {
    {FitStatus::kConverged, "converged"}, {FitStatus::kNotConverged, "not_converged"}, {FitStatus::kFailed, "failed"}};
constexpr EnumName<Strategy> kStrategyNames[] = {{Strategy::kJoint, "joint"}, {Strategy::kStepwise, "stepwise"}};

}  // namespace

const char* ToString(FitStatus v) { return NameOf(kStatusNames, v); }
const char* ToString(Strategy v) { return NameOf(kStrategyNames, v); }
bool FromString(const std::string& s, FitStatus* v) { return ValueOf(kStatusNames, s, v); }
bool FromString(const std::string& s, Strategy* v) { return ValueOf(kStrategyNames, s, v); }
template <>
std::vector<std::string> AllStrings<FitStatus>() { return NamesOf(kStatusNames); }
template <>
std::vector<std::string> AllStrings<Strategy>() { return NamesOf(kStrategyNames); }

}  // namespace incal
