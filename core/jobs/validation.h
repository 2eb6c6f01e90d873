// How compare splits a dataset into fit and validation stations
// (docs/compare.md, "Validation"). Each fold is one plain fit whose held-out
// stations are the fold's validation stations.
#ifndef INCAL_VALIDATION_H_
#define INCAL_VALIDATION_H_

#include <string>
#include <vector>

#include "data/dataset.h"
#include "fit/fit_config.h"

namespace incal {

enum class ValidationKind {
  kHoldout,                 // the base config's evaluation.holdout: one fold
  kKFold,                   // stations shuffled with `seed`, dealt into k folds
  kLeaveOneInclinationOut,  // one fold per stand inclination (within tolerance_deg)
  kLeaveToolfaceSectorOut,  // one fold per toolface sector of sector_deg
  kLeaveGroupOut,           // one fold per value of a text column (e.g. run)
  kNone,                    // one fit of every station, nothing held out
};
const char* ToString(ValidationKind k);

struct ValidationSpec {
  ValidationKind kind = ValidationKind::kHoldout;
  long k = 5;
  unsigned long seed = 1;
  double sector_deg = 90;
  double tolerance_deg = 0.5;
  std::string column;  // leave-group-out
  // Whether the validation leaves whole stand positions out: the kinds that
  // reveal extrapolation.
  bool LeavesPositionsOut() const {
    return kind == ValidationKind::kLeaveOneInclinationOut || kind == ValidationKind::kLeaveToolfaceSectorOut ||
           kind == ValidationKind::kLeaveGroupOut;
  }
};

struct Fold {
  std::string name;
  std::vector<bool> validation;  // per station
  size_t count() const;
};

// The folds of `data`. `base_holdout` serves kHoldout. Errors (a ConfigError
// or DataError naming `where`) for folds that cannot be made: k beyond the
// station count, an empty fold set, a missing group column.
std::vector<Fold> MakeFolds(const ValidationSpec& spec, const Dataset& data, const HoldoutSpec& base_holdout,
                            const std::string& where);

}  // namespace incal

#endif  // INCAL_VALIDATION_H_
