// report.html of a fit: the summary, the before/after error histograms,
// errors against inclination and toolface, the normalised residuals, the
// coefficients and the correlation heat map, in one self-contained page.
#ifndef INCAL_OUTPUTS_FIT_REPORT_HTML_H_
#define INCAL_OUTPUTS_FIT_REPORT_HTML_H_

#include <string>

#include "fit/fit.h"

namespace incal {

std::string FitReportHtml(const FitResult& r);

}  // namespace incal

#endif  // INCAL_OUTPUTS_FIT_REPORT_HTML_H_
