// The outcome of one fit in a job (a comparison row, a batch row): the
// fit's own status, or `error` when there is no fit (a config or data
// error, a plugin that failed to load).
#ifndef INCAL_JOBS_RUN_STATUS_H_
#define INCAL_JOBS_RUN_STATUS_H_

#include <string>
#include <vector>

#include "base/enum_names.h"
#include "fit/fit_types.h"

namespace incal {

enum class RunStatus { kConverged, kNotConverged, kFailed, kError };

RunStatus StatusOf(FitStatus fit);
const char* ToString(RunStatus v);  // converged | not_converged | failed | error
bool FromString(const std::string& s, RunStatus* v);
template <>
std::vector<std::string> AllStrings<RunStatus>();

}  // namespace incal

#endif  // INCAL_JOBS_RUN_STATUS_H_
