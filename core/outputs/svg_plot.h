// Plots as inline SVG for the HTML reports (docs/decisions.md, "Plots are
// SVG written here"): histograms, scatter plots, bars and heat maps. Each
// returns a <figure class="plot"> holding one <svg>; hovering a point, bar or
// cell shows its <title> (the station id, the value).
#ifndef INCAL_SVG_PLOT_H_
#define INCAL_SVG_PLOT_H_

#include <string>
#include <vector>

namespace incal {
namespace svg {

// A colour per series index, distinguishable and colour-blind safe (Okabe-Ito).
const char* Colour(size_t i);
// Text for HTML and SVG: &, <, >, " escaped; invalid UTF-8 replaced.
std::string Escape(const std::string& s);

struct Series {
  std::string label;
  std::vector<double> values;
};
// Overlaid histograms on shared bins (outlines with a light fill).
std::string Histogram(const std::string& id, const std::string& title, const std::string& x_label,
                      const std::vector<Series>& series, int bins = 30, const std::string& y_label = "stations");
// The Append* forms append the figure to *out: a report of many points is
// not copied once more from a figure of its own.
void AppendHistogram(std::string* out, const std::string& id, const std::string& title, const std::string& x_label,
                     const std::vector<Series>& series, int bins = 30, const std::string& y_label = "stations");

struct Point {
  double x = 0, y = 0;
  std::string tip;     // shown on hover
  std::string label;   // written beside the point when not empty (flagged stations)
  // Or the hover text in parts, joined only as it is written (a report has
  // thousands of points, whose texts would each be a string): *where
  // (shared by the points of one station), what, the value to `digits`
  // significant digits, unit.
  const std::string* where = nullptr;  // not owned: alive until the plot is written
  const char* what = "";
  double value = 0;
  int digits = 4;
  const char* unit = "";
};
struct PointSeries {
  std::string label;
  std::vector<Point> points;
};
// threshold > 0 draws a dashed horizontal line at y = threshold. A series of
// more than kMaxScatterPoints points is thinned to every k-th point (labelled
// points are always kept) and the title says so: a report of 100 000
// stations stays a few megabytes.
constexpr size_t kMaxScatterPoints = 2000;
// The thinning stride for n points, and the title that says it; callers
// with many points thin before building them (their hover texts cost).
inline size_t ScatterStride(size_t n) { return n > kMaxScatterPoints ? (n + kMaxScatterPoints - 1) / kMaxScatterPoints : 1; }
std::string ThinnedTitle(const std::string& title, size_t stride);
// kDays: x is days since 1970-01-01 (UTC), ticked as dates (2026-03-15).
enum class ScatterX { kNumber, kDays };
std::string Scatter(const std::string& id, const std::string& title, const std::string& x_label,
                    const std::string& y_label, const std::vector<PointSeries>& series, double threshold = 0,
                    ScatterX x_kind = ScatterX::kNumber);
void AppendScatter(std::string* out, const std::string& id, const std::string& title, const std::string& x_label,
                   const std::string& y_label, const std::vector<PointSeries>& series, double threshold = 0,
                   ScatterX x_kind = ScatterX::kNumber);

struct Bar {
  std::string label;
  double value = 0;
  double low = 0, high = 0;  // a spread (e.g. min and max over folds); equal to value for none
  std::string tip;
};
// Horizontal bars, one per entry, with the spread as a whisker.
std::string Bars(const std::string& id, const std::string& title, const std::string& x_label,
                 const std::vector<Bar>& bars);

// A symmetric matrix with values in [-1, 1] (a correlation matrix).
std::string HeatMap(const std::string& id, const std::string& title, const std::vector<std::string>& names,
                    const std::vector<std::vector<double>>& values);
void AppendHeatMap(std::string* out, const std::string& id, const std::string& title,
                   const std::vector<std::string>& names, const std::vector<std::vector<double>>& values);

}  // namespace svg
}  // namespace incal

#endif  // INCAL_SVG_PLOT_H_
