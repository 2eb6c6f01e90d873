// report.html of a comparison: the ranked table with each variant's
// warnings, the validation error histograms, the per-fold spread of the
// ranking column, and BIC (docs/compare.md, "Outputs").
#ifndef INCAL_JOBS_COMPARE_REPORT_HTML_H_
#define INCAL_JOBS_COMPARE_REPORT_HTML_H_

#include <string>

#include "jobs/compare.h"

namespace incal {

std::string ComparisonReportHtml(const Comparison& c);

}  // namespace incal

#endif  // INCAL_JOBS_COMPARE_REPORT_HTML_H_
