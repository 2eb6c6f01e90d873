// How a dataset is split into fit and validation stations, for compare and
// the certificate (docs/compare.md, "Validation"): each fold is one plain fit
// whose held-out stations are the fold's validation stations. The spec
// itself is in fit_config.h, beside the holdout.
#ifndef INCAL_VALIDATION_H_
#define INCAL_VALIDATION_H_

#include <string>
#include <vector>

#include "data/dataset.h"
#include <yaml-cpp/yaml.h>

#include "fit/fit_config.h"
#include "io/yaml_util.h"

namespace incal {

const char* ToString(ValidationKind k);

// A validation spec as compare's `validation:` and the certificate's
// `certificate.validation:` give it (docs/compare.md); `key` names it in
// messages. Empty or null: the default (kind holdout).
ValidationSpec ReadValidationSpec(const YamlReader& r, YAML::Node node, const std::string& key);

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
