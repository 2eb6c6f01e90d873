// The numeric columns of comparison.csv a comparison may rank by
// (compare config `rank_by`); smaller is better in each.
#ifndef INCAL_JOBS_RANK_COLUMN_H_
#define INCAL_JOBS_RANK_COLUMN_H_

#include <string>
#include <vector>

#include "base/enum_names.h"

namespace incal {

enum class RankColumn {
  kValRmsInc,
  kValRmsTf,
  kValRmsAzi,
  kValMaxInc,
  kValMaxTf,
  kValMaxAzi,
  kFitRmsInc,
  kFitRmsTf,
  kFitRmsAzi,
  kAic,
  kBic,
  kCost,
  kTimeMs,
};

const char* ToString(RankColumn v);  // its comparison.csv name: val_rms_inc, ..., time_ms
bool FromString(const std::string& s, RankColumn* v);
template <>
std::vector<std::string> AllStrings<RankColumn>();

// A held-out error column (val_*), which needs held-out stations.
bool IsValidationColumn(RankColumn v);

}  // namespace incal

#endif  // INCAL_JOBS_RANK_COLUMN_H_
