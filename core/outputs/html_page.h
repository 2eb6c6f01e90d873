// The pieces every HTML report is made of: one self-contained page (no
// network, no scripts), tables and numbers (docs/formats.md, "report.html").
#ifndef INCAL_OUTPUTS_HTML_PAGE_H_
#define INCAL_OUTPUTS_HTML_PAGE_H_

#include <string>
#include <vector>

namespace incal {
namespace html {

// A whole page: the head with `title` and the style, then `body`.
std::string Page(const std::string& title, std::string body);
// The page up to its body, for a page built in place; EndPage closes it.
std::string PageHead(const std::string& title);
void EndPage(std::string* page);
// A table: header cells and rows of cells already in HTML.
std::string Table(const std::string& css_class, const std::vector<std::string>& header,
                  const std::vector<std::vector<std::string>>& rows);
// v as printf's `fmt` would write it; empty for a non-finite value.
std::string Number(double v, const char* fmt = "%.4g");

}  // namespace html
}  // namespace incal

#endif  // INCAL_OUTPUTS_HTML_PAGE_H_
