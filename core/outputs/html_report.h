// The HTML reports (docs/formats.md, "report.html"): one self-contained file
// each (inline CSS and SVG, no scripts, fonts or network), for a fit and for
// a comparison.
#ifndef INCAL_HTML_REPORT_H_
#define INCAL_HTML_REPORT_H_

#include <string>
#include <vector>

#include "fit/fit.h"

namespace incal {

struct Comparison;

std::string FitReportHtml(const FitResult& r);
std::string ComparisonReportHtml(const Comparison& c);

namespace html {
// The page around a body: title, the stylesheet, a footer with the version.
std::string Page(const std::string& title, std::string body);
// The same in two parts, for a page built in place: PageHead(title), then
// the body appended, then EndPage(&page).
std::string PageHead(const std::string& title);
void EndPage(std::string* page);
// A table: header cells, then rows of cells (already escaped HTML).
std::string Table(const std::string& css_class, const std::vector<std::string>& header,
                  const std::vector<std::vector<std::string>>& rows);
// Numbers for tables: %.4g, or "" for none.
std::string Number(double v, const char* fmt = "%.4g");
}  // namespace html

}  // namespace incal

#endif  // INCAL_HTML_REPORT_H_
