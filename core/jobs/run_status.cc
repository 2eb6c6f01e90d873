#include "jobs/run_status.h"

namespace incal {
namespace {

constexpr EnumName<RunStatus> kRunStatusNames[] = {{RunStatus::kConverged, "converged"},
                                                   {RunStatus::kNotConverged, "not_converged"},
                                                   {RunStatus::kFailed, "failed"},
                                                   {RunStatus::kError, "error"}};

}  // namespace

RunStatus StatusOf(FitStatus fit) {
  switch (fit) {
    case FitStatus::kConverged: return RunStatus::kConverged;
    case FitStatus::kNotConverged: return RunStatus::kNotConverged;
    case FitStatus::kFailed: return RunStatus::kFailed;
  }
  return RunStatus::kFailed;
}

const char* ToString(RunStatus v) { return NameOf(kRunStatusNames, v); }
bool FromString(const std::string& s, RunStatus* v) { return ValueOf(kRunStatusNames, s, v); }
template <>
std::vector<std::string> AllStrings<RunStatus>() { return NamesOf(kRunStatusNames); }

}  // namespace incal
