// Which differences between compared variants are noise (docs/compare.md,
// "Significance"): for every ranked variant, its validation RMS (DEV, RB,
// AZIM) and ranking criterion minus the best variant's, with an interval
// from a paired bootstrap over the held-out units (stations, or whole folds
// when the validation holds out whole positions or runs), the same
// resamples for every variant. A variant is the same as the best when the
// criterion's interval contains zero; the recommended variant is the one
// with the fewest coefficients among those (the one-standard-error rule).
#ifndef INCAL_SIGNIFICANCE_H_
#define INCAL_SIGNIFICANCE_H_

#include <optional>
#include <string>
#include <vector>

#include "jobs/rank_column.h"

namespace incal {

struct Comparison;

// compare's `significance:` (docs/compare.md, "Significance").
struct SignificanceSpec {
  long resamples = 1000;        // 0: no bootstrap
  unsigned long seed = 1;       // the resamples are the same for the same seed
  double level = 0.95;          // of the interval
  double negligible_deg = 1e-6;  // differences this small are the same (two solvers agree to ~1e-9 deg)
};

// A variant's value minus the best's, and its interval.
struct Difference {
  std::optional<double> value, lo, hi;
};

struct VariantSignificance {
  Difference inc, tf, azi, criterion;  // val_rms_inc, val_rms_tf, val_rms_azi, and `criterion`'s column
  bool same_as_best = false;
  bool recommended = false;
};

struct DatasetSignificance {
  bool assessed = false;
  std::string why_not;  // when not assessed
  RankColumn criterion = RankColumn::kValRmsAzi;  // rank_by when it is a validation column
  std::string unit;     // "station" or "fold": what was resampled
  size_t units = 0;
  size_t best = 0;                    // outcome index
  std::optional<size_t> recommended;  // outcome index
  std::string reason;                 // why it is recommended
};

// Fills each ranked outcome's significance and the comparison's per dataset;
// the resamples on `jobs` threads, the same for any number.
void AssessSignificance(const SignificanceSpec& spec, int jobs, Comparison* c);

}  // namespace incal

#endif  // INCAL_SIGNIFICANCE_H_
