#include "outputs/html_page.h"

#include <cstdio>

#include "base/number_text.h"
#include "incal/version.h"
#include "outputs/svg_plot.h"

namespace incal {
namespace html {

std::string Number(double v, const char* fmt) {
  if (fmt[0] == '%' && fmt[1] == '.' && fmt[2] >= '1' && fmt[2] <= '9' && fmt[3] == 'g' && !fmt[4])
    return FormatG(v, fmt[2] - '0');  // the common cases, without printf's cost
  if (fmt[0] == '%' && fmt[1] == 'g' && !fmt[2]) return FormatG(v, 6);
  char buf[48];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

std::string Table(const std::string& css_class, const std::vector<std::string>& header,
                  const std::vector<std::vector<std::string>>& rows) {
  std::string s = "<table class=\"" + css_class + "\">\n<thead><tr>";
  for (const auto& h : header) s += "<th>" + h + "</th>";
  s += "</tr></thead>\n<tbody>\n";
  for (const auto& r : rows) {
    s += "<tr>";
    for (const auto& c : r) s += "<td>" + c + "</td>";
    s += "</tr>\n";
  }
  return s + "</tbody>\n</table>\n";
}

std::string PageHead(const std::string& title) {
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" + svg::Escape(title) +
         "</title>\n<style>\n"
         "body{font-family:sans-serif;margin:24px;color:#222;max-width:1300px}\n"
         "h1{font-size:22px}h2{font-size:18px;margin-top:28px;border-bottom:1px solid #ccc}\n"
         "table{border-collapse:collapse;margin:8px 0;font-size:13px}\n"
         "th,td{border:1px solid #ccc;padding:3px 7px;text-align:right}th{background:#f2f2f2}\n"
         "td:first-child,th:first-child{text-align:left}\n"
         ".bad{background:#fde0dc}.warn{background:#fff4d6}.good{background:#e3f4e1}\n"
         ".plots{display:flex;flex-wrap:wrap;gap:12px}figure.plot{margin:0}\n"
         "svg text{font-family:sans-serif}svg .t{font-size:14px;font-weight:bold}svg .tick{font-size:10px;fill:#444}\n"
         "svg .lbl{font-size:12px}svg .leg{font-size:11px}svg .flag{font-size:10px;fill:#b00}\n"
         "svg .frame{fill:none;stroke:#888}svg .grid{stroke:#e4e4e4}svg .limit{stroke:#b00;stroke-dasharray:4 3}\n"
         "svg .hit{fill:transparent}svg .hit:hover{fill:rgba(0,0,0,.12)}svg circle:hover{stroke:#000;stroke-width:2}\n"
         "svg .whisker{stroke:#000;stroke-width:1.2}\n"
         "ul.warnings li{margin:3px 0}.note{color:#555;font-size:13px}\n"
         "figcaption.legend{font-size:12px;max-width:536px;margin-left:64px}figcaption.legend span{margin-right:10px;white-space:nowrap}\n"
         "figcaption.legend i{display:inline-block;width:10px;height:10px;margin-right:4px}\n"
         "table.summary td{text-align:left}table.ranking td:nth-child(2),table.ranking td:last-child{text-align:left}\n"
         "table.coefficients td:nth-child(2),table.coefficients td:last-child{text-align:left}\n"
         "</style>\n</head>\n<body>\n";
}

void EndPage(std::string* page) {
  *page += "<p class=\"note\">Written by incal ";
  *page += INCAL_VERSION;
  *page += ". Hover over a point, bar or cell for its station or value.</p>\n</body>\n</html>\n";
}

std::string Page(const std::string& title, std::string body) {
  std::string page = PageHead(title);
  page.reserve(page.size() + body.size() + 256);
  page += body;
  EndPage(&page);
  return page;
}

}  // namespace html
}  // namespace incal
