// What `incal fit` prints: the fit's status, the before/after table of
// angle (or field) errors, residuals and field QC, and what the fit found
// worth a word (gauge, static intervals, outliers, weak coefficients).
#ifndef INCAL_OUTPUTS_FIT_SUMMARY_TEXT_H_
#define INCAL_OUTPUTS_FIT_SUMMARY_TEXT_H_

#include <string>

#include "fit/fit.h"

namespace incal {

std::string SummaryText(const FitResult& result);

}  // namespace incal

#endif  // INCAL_OUTPUTS_FIT_SUMMARY_TEXT_H_
