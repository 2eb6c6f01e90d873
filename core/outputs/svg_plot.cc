#include "outputs/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <cstdio>
#include <cstring>
#include <string_view>

#include "base/number_text.h"
#include "base/utf8.h"

namespace incal {
namespace svg {
namespace {

constexpr double kW = 600, kH = 320;                          // plot size
constexpr double kLeft = 64, kRight = 16, kTop = 34, kBottom = 46;  // margins

// Pixel coordinates: two decimals are far below a pixel (and to_chars is
// several times faster than snprintf, which dominated the report's cost).
std::string N(double v) {
  std::string s;
  AppendFixed(&s, v, 2);
  return s;
}
// Tick labels and values: 4 significant digits, but whole counts up to a
// million in full (40000, not 4e+04). At most 64 characters.
char* PutG(char* out, double v) {
  return std::fabs(v) < 1e6 && v == std::floor(v) ? FormatFixed(out, v, 0) : FormatGeneral(out, v, 4);
}
std::string G(double v) {
  char buf[64];
  return std::string(buf, PutG(buf, v));
}

// The hot loops (a point, a bar, a cell) append in place: the chains of
// `+` made a temporary string per element, which cost more than the numbers.
void AddN(std::string* s, double v) { AppendFixed(s, v, 2); }
bool NeedsEscape(std::string_view raw) {
  for (unsigned char c : raw)
    if (c >= 0x80 || c == '&' || c == '<' || c == '>' || c == '"') return true;
  return false;
}
void AddEscaped(std::string* s, const std::string& raw) {
  for (unsigned char c : raw)
    if (c >= 0x80 || c == '&' || c == '<' || c == '>' || c == '"') {
      *s += Escape(raw);
      return;
    }
  *s += raw;
}

struct Axis {
  double lo = 0, hi = 1;
  double pixel_lo = 0, pixel_hi = 1;
  double Map(double v) const { return pixel_lo + (v - lo) / (hi - lo) * (pixel_hi - pixel_lo); }
};

// Round tick positions covering [lo, hi] (1, 2, 5 times a power of ten).
std::vector<double> Ticks(double lo, double hi, int target = 6) {
  const double span = hi - lo;
  const double raw = span / target;
  const double mag = std::pow(10, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  std::vector<double> t;
  for (double v = std::ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) t.push_back(std::fabs(v) < step * 1e-9 ? 0 : v);
  return t;
}

void Range(double* lo, double* hi, bool include_zero) {
  if (include_zero) *lo = std::min(*lo, 0.0), *hi = std::max(*hi, 0.0);
  if (!(*hi > *lo)) {
    const double pad = std::max(std::fabs(*lo) * 0.1, 1e-12);
    *lo -= pad, *hi += pad;
  }
  const double pad = (*hi - *lo) * 0.04;
  if (!include_zero || *lo < 0) *lo -= pad;
  *hi += pad;
}

std::string Open(const std::string& id, const std::string& title, const std::string& kind) {
  return "<figure class=\"plot\" id=\"" + Escape(id) + "\" data-kind=\"" + kind + "\">\n<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 " +
         N(kW) + " " + N(kH) + "\" width=\"" + N(kW) + "\" height=\"" + N(kH) + "\" role=\"img\">\n<title>" +
         Escape(title) + "</title>\n<text class=\"t\" x=\"" + N(kW / 2) + "\" y=\"20\" text-anchor=\"middle\">" +
         Escape(title) + "</text>\n";
}
std::string Close(const std::string& caption = "") { return "</svg>\n" + caption + "</figure>\n"; }

// Tick labels that tell the ticks apart: 4 significant digits, more when a
// narrow range about a large value (a scale of 5.0012e-5 +- 1e-9) would
// label every tick alike.
std::vector<std::string> TickTexts(const std::vector<double>& ticks) {
  std::vector<std::string> texts;
  for (int digits = 4; digits <= 15; ++digits) {
    texts.clear();
    for (double t : ticks) {
      char buf[64];
      texts.emplace_back(buf, digits == 4 ? PutG(buf, t) : FormatGeneral(buf, t, digits));
    }
    bool distinct = true;
    for (size_t i = 1; i < texts.size(); ++i) distinct = distinct && texts[i] != texts[i - 1];
    if (distinct) break;
  }
  return texts;
}

// A day count since 1970-01-01 as its UTC date, "2026-03-15".
std::string DayText(double days) {
  const std::time_t t = static_cast<std::time_t>(std::floor(days + 1e-9) * 86400.0);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d", &tm);
  return buf;
}

std::string Frame(const Axis& x, const Axis& y, const std::string& x_label, const std::string& y_label,
                  ScatterX x_kind = ScatterX::kNumber) {
  std::string s = "<rect class=\"frame\" x=\"" + N(kLeft) + "\" y=\"" + N(kTop) + "\" width=\"" + N(kW - kLeft - kRight) +
                  "\" height=\"" + N(kH - kTop - kBottom) + "\"/>\n";
  std::string previous;  // day ticks closer than a day would repeat a date
  const std::vector<double> x_ticks = Ticks(x.lo, x.hi);
  const std::vector<std::string> x_texts = TickTexts(x_ticks);
  for (size_t i = 0; i < x_ticks.size(); ++i) {
    const double t = x_ticks[i];
    const std::string text = x_kind == ScatterX::kDays ? DayText(t) : x_texts[i];
    if (text == previous) continue;
    previous = text;
    const double px = x.Map(t);
    s += "<line class=\"grid\" x1=\"" + N(px) + "\" y1=\"" + N(kTop) + "\" x2=\"" + N(px) + "\" y2=\"" + N(kH - kBottom) + "\"/>";
    s += "<text class=\"tick\" x=\"" + N(px) + "\" y=\"" + N(kH - kBottom + 14) + "\" text-anchor=\"middle\">" +
         text + "</text>\n";
  }
  const std::vector<double> y_ticks = Ticks(y.lo, y.hi, 5);
  const std::vector<std::string> y_texts = TickTexts(y_ticks);
  for (size_t i = 0; i < y_ticks.size(); ++i) {
    const double t = y_ticks[i];
    const double py = y.Map(t);
    s += "<line class=\"grid\" x1=\"" + N(kLeft) + "\" y1=\"" + N(py) + "\" x2=\"" + N(kW - kRight) + "\" y2=\"" + N(py) + "\"/>";
    s += "<text class=\"tick\" x=\"" + N(kLeft - 4) + "\" y=\"" + N(py + 4) + "\" text-anchor=\"end\">" + y_texts[i] + "</text>\n";
  }
  s += "<text class=\"lbl\" x=\"" + N((kLeft + kW - kRight) / 2) + "\" y=\"" + N(kH - 8) + "\" text-anchor=\"middle\">" +
       Escape(x_label) + "</text>\n";
  s += "<text class=\"lbl\" transform=\"translate(14," + N((kTop + kH - kBottom) / 2) + ") rotate(-90)\" text-anchor=\"middle\">" +
       Escape(y_label) + "</text>\n";
  return s;
}

// The legend as HTML under the plot, so long variant names wrap.
std::string Legend(const std::vector<std::string>& labels) {
  std::string s = "<figcaption class=\"legend\">";
  for (size_t i = 0; i < labels.size(); ++i)
    s += std::string("<span><i style=\"background:") + Colour(i) + "\"></i>" + Escape(labels[i]) + "</span> ";
  return s + "</figcaption>\n";
}

std::string Empty(const std::string& id, const std::string& title, const std::string& why) {
  return Open(id, title, "empty") + "<text class=\"lbl\" x=\"" + N(kW / 2) + "\" y=\"" + N(kH / 2) +
         "\" text-anchor=\"middle\">" + Escape(why) + "</text>\n" + Close();
}

}  // namespace

std::string ThinnedTitle(const std::string& title, size_t stride) {
  return stride > 1 ? title + " (every " + std::to_string(stride) + "th point; labelled ones always)" : title;
}

const char* Colour(size_t i) {
  static const char* k[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000", "#F0E442"};
  return k[i % 8];
}

std::string Escape(const std::string& raw) {
  // Most texts are plain ASCII with nothing to escape: returned as they are.
  bool plain = true;
  for (unsigned char c : raw)
    if (c >= 0x80 || c == '&' || c == '<' || c == '>' || c == '"') {
      plain = false;
      break;
    }
  if (plain) return raw;
  const std::string s = ToValidUtf8(raw);
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

namespace {

// The bin edges (in pixels and as labels) and the bars' width, formatted
// once for every series.
struct HistogramBins {
  double lo, hi, width;
  std::vector<std::string> edge_px, edge_label;
  std::string bar_width;
};

// One series: its outline, then a hover target per non-empty bin.
void AppendHistogramSeries(const std::string& label_in, size_t k, size_t series_count,
                           const std::vector<size_t>& counts, const HistogramBins& bins, const Axis& x, const Axis& y,
                           std::string* out) {
  std::string& s = *out;
  const int n = static_cast<int>(counts.size());
  std::string path = "M" + bins.edge_px[0] + "," + N(y.Map(0));
  for (int b = 0; b < n; ++b) {
    const std::string y_px = N(y.Map(static_cast<double>(counts[b])));
    path += " L";
    path += bins.edge_px[b];
    path += ',';
    path += y_px;
    path += " L";
    path += bins.edge_px[b + 1];
    path += ',';
    path += y_px;
  }
  path += " L" + N(x.Map(bins.hi)) + "," + N(y.Map(0)) + " Z";
  s += "<path class=\"series\" data-series=\"" + Escape(label_in) + "\" d=\"" + path + "\" fill=\"" + Colour(k) +
       "\" fill-opacity=\"" + (series_count <= 2 ? "0.18" : "0") + "\" stroke=\"" + Colour(k) +
       "\" stroke-width=\"1.5\"/>\n";
  const std::string label = Escape(label_in);
  for (int b = 0; b < n; ++b) {  // hover targets
    if (!counts[b]) continue;
    const double top_px = y.Map(static_cast<double>(counts[b]));
    s += "<rect class=\"hit\" x=\"";
    s += bins.edge_px[b];
    s += "\" y=\"";
    AddN(&s, top_px);
    s += "\" width=\"";
    s += bins.bar_width;
    s += "\" height=\"";
    AddN(&s, y.Map(0) - top_px);
    s += "\"><title>";
    s += label;
    s += ": ";
    s += std::to_string(counts[b]);
    s += " in [";
    s += bins.edge_label[b];
    s += ", ";
    s += bins.edge_label[b + 1];
    s += ")</title></rect>\n";
  }
}

}  // namespace

void AppendHistogram(std::string* out, const std::string& id, const std::string& title, const std::string& x_label,
                     const std::vector<Series>& series, int bins, const std::string& y_label) {
  double lo = 1e300, hi = -1e300;
  for (const auto& se : series)
    for (double v : se.values)
      if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  if (lo > hi) {
    *out += Empty(id, title, "no values");
    return;
  }
  if (!(hi > lo)) lo -= 0.5, hi += 0.5;
  const double width = (hi - lo) / bins;
  std::vector<std::vector<size_t>> counts(series.size(), std::vector<size_t>(bins, 0));
  size_t top = 1;
  for (size_t k = 0; k < series.size(); ++k)
    for (double v : series[k].values) {
      if (!std::isfinite(v)) continue;
      const int b = std::min(bins - 1, static_cast<int>((v - lo) / width));
      top = std::max(top, ++counts[k][b]);
    }
  Axis x{lo, hi, kLeft, kW - kRight}, y{0, top * 1.15, kH - kBottom, kTop};
  *out += Open(id, title, "histogram");
  *out += Frame(x, y, x_label, y_label);
  HistogramBins edges{lo, hi, width, std::vector<std::string>(bins + 1), std::vector<std::string>(bins + 1), ""};
  for (int b = 0; b <= bins; ++b) {
    edges.edge_px[b] = N(x.Map(lo + b * width));
    edges.edge_label[b] = G(lo + b * width);
  }
  edges.bar_width = N(x.Map(lo + width) - x.Map(lo));
  for (size_t k = 0; k < series.size(); ++k)
    AppendHistogramSeries(series[k].label, k, series.size(), counts[k], edges, x, y, out);
  std::vector<std::string> labels;
  for (const auto& se : series) labels.push_back(se.label + " (n=" + std::to_string(se.values.size()) + ")");
  *out += Close(Legend(labels));
}

std::string Histogram(const std::string& id, const std::string& title, const std::string& x_label,
                      const std::vector<Series>& series, int bins, const std::string& y_label) {
  std::string s;
  AppendHistogram(&s, id, title, x_label, series, bins, y_label);
  return s;
}

namespace {

// Every stride-th point of each series, and every labelled one.
std::vector<PointSeries> ThinSeries(const std::vector<PointSeries>& all, size_t stride) {
  std::vector<PointSeries> thinned;
  for (const auto& se : all) {
    PointSeries t{se.label, {}};
    for (size_t i = 0; i < se.points.size(); ++i)
      if (i % stride == 0 || !se.points[i].label.empty()) t.points.push_back(se.points[i]);
    thinned.push_back(std::move(t));
  }
  return thinned;
}

// A shared text part's length and whether it is plain, found once per
// part: the points of a station (and of a series) share them.
struct TextPart {
  const void* part = nullptr;
  std::string_view text;
  bool plain = false;
  const TextPart& Of(const void* part_in, std::string_view text_in) {
    if (part_in != part) part = part_in, text = text_in, plain = !NeedsEscape(text_in);
    return *this;
  }
  const TextPart& Of(const char* c) { return c == part ? *this : Of(c, c); }
};
struct PointTextParts {
  TextPart where, what, unit;
};

// The common point (a shared hover text that needs no escaping, no label)
// in one piece: a report has thousands, and a dozen appends each cost more
// than its numbers. False when the point is not one.
bool AppendPlainPoint(const Point& p, double px, double py, PointTextParts* parts, std::string* s) {
  if (!p.where) return false;
  const TextPart& where = parts->where.Of(p.where, *p.where);
  const TextPart& what = parts->what.Of(p.what);
  const TextPart& unit = parts->unit.Of(p.unit);
  if (!(p.label.empty() && where.text.size() <= 160 && what.text.size() <= 40 && unit.text.size() <= 40 &&
        std::fabs(px) < 1e6 && std::fabs(py) < 1e6 && where.plain && what.plain && unit.plain))
    return false;
  char buf[400];  // 63 of markup, two coordinates and a value (< 70), 240 of text
  char* c = buf;
  auto put = [&c](const char* text, size_t n) {
    std::memcpy(c, text, n);
    c += n;
  };
  put("<circle cx=\"", 12);
  c = FormatFixed(c, px, 2);
  put("\" cy=\"", 6);
  c = FormatFixed(c, py, 2);
  put("\" r=\"2.6\"><title>", 17);
  put(where.text.data(), where.text.size());
  put(what.text.data(), what.text.size());
  c = FormatGeneral(c, p.value, p.digits);
  put(unit.text.data(), unit.text.size());
  put("</title></circle>\n", 18);
  s->append(buf, static_cast<size_t>(c - buf));
  return true;
}

void AppendPoint(const Point& p, const Axis& x, const Axis& y, PointTextParts* parts, std::string* s) {
  if (!std::isfinite(p.x) || !std::isfinite(p.y)) return;
  if (AppendPlainPoint(p, x.Map(p.x), y.Map(p.y), parts, s)) return;
  *s += "<circle cx=\"";
  AddN(s, x.Map(p.x));
  *s += "\" cy=\"";
  AddN(s, y.Map(p.y));
  *s += "\" r=\"2.6\"><title>";
  if (p.where) {
    AddEscaped(s, *p.where);
    AddEscaped(s, p.what);
    AppendG(s, p.value, p.digits);
    AddEscaped(s, p.unit);
  } else {
    AddEscaped(s, p.tip);
  }
  *s += "</title></circle>";
  if (!p.label.empty())
    *s += "<text class=\"flag\" x=\"" + N(x.Map(p.x) + 4) + "\" y=\"" + N(y.Map(p.y) - 4) + "\">" + Escape(p.label) +
          "</text>";
  *s += '\n';
}

}  // namespace

void AppendScatter(std::string* out, const std::string& id, const std::string& title_in, const std::string& x_label,
                   const std::string& y_label, const std::vector<PointSeries>& all, double threshold, ScatterX x_kind) {
  size_t largest = 0;
  for (const auto& se : all) largest = std::max(largest, se.points.size());
  const size_t stride = ScatterStride(largest);
  const std::string title = ThinnedTitle(title_in, stride);
  const std::vector<PointSeries> thinned = stride > 1 ? ThinSeries(all, stride) : std::vector<PointSeries>();
  const std::vector<PointSeries>& series = stride > 1 ? thinned : all;
  double xlo = 1e300, xhi = -1e300, ylo = 1e300, yhi = -1e300;
  for (const auto& se : series)
    for (const auto& p : se.points)
      if (std::isfinite(p.x) && std::isfinite(p.y))
        xlo = std::min(xlo, p.x), xhi = std::max(xhi, p.x), ylo = std::min(ylo, p.y), yhi = std::max(yhi, p.y);
  if (xlo > xhi) {
    *out += Empty(id, title, "no values");
    return;
  }
  if (threshold > 0) yhi = std::max(yhi, threshold);
  Range(&xlo, &xhi, false);
  Range(&ylo, &yhi, threshold > 0);
  Axis x{xlo, xhi, kLeft, kW - kRight}, y{ylo, yhi, kH - kBottom, kTop};
  size_t bytes = 4096;  // frame and legend; then a point's markup and hover text
  for (const auto& se : series)
    for (const auto& p : se.points) bytes += 80 + (p.where ? p.where->size() + 24 : p.tip.size()) + p.label.size();
  std::string& s = *out;
  s.reserve(s.size() + bytes);
  s += Open(id, title, "scatter");
  s += Frame(x, y, x_label, y_label, x_kind);
  if (threshold > 0)
    s += "<line class=\"limit\" x1=\"" + N(kLeft) + "\" y1=\"" + N(y.Map(threshold)) + "\" x2=\"" + N(kW - kRight) +
         "\" y2=\"" + N(y.Map(threshold)) + "\"/>\n";
  PointTextParts parts;
  for (size_t k = 0; k < series.size(); ++k) {
    s += "<g class=\"series\" data-series=\"" + Escape(series[k].label) + "\" fill=\"" + Colour(k) + "\">\n";
    for (const auto& p : series[k].points) AppendPoint(p, x, y, &parts, &s);
    s += "</g>\n";
  }
  std::vector<std::string> labels;
  for (const auto& se : series) labels.push_back(se.label);
  s += Close(Legend(labels));
}

std::string Scatter(const std::string& id, const std::string& title, const std::string& x_label,
                    const std::string& y_label, const std::vector<PointSeries>& series, double threshold,
                    ScatterX x_kind) {
  std::string s;
  AppendScatter(&s, id, title, x_label, y_label, series, threshold, x_kind);
  return s;
}

std::string Bars(const std::string& id, const std::string& title, const std::string& x_label,
                 const std::vector<Bar>& bars) {
  double hi = 0, lo = 0;
  for (const auto& b : bars)
    if (std::isfinite(b.value)) hi = std::max({hi, b.value, b.high}), lo = std::min({lo, b.value, b.low});
  if (bars.empty()) return Empty(id, title, "no values");
  Range(&lo, &hi, true);
  const double row = std::max(14.0, std::min(26.0, (kH - kTop - kBottom) / bars.size()));
  const double height = kTop + kBottom + row * bars.size();
  const double left = 190;
  Axis x{lo, hi, left, kW - kRight};
  std::string s = "<figure class=\"plot\" id=\"" + Escape(id) + "\" data-kind=\"bars\">\n<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 " +
                  N(kW) + " " + N(height) + "\" width=\"" + N(kW) + "\" height=\"" + N(height) + "\" role=\"img\">\n<title>" +
                  Escape(title) + "</title>\n<text class=\"t\" x=\"" + N(kW / 2) + "\" y=\"20\" text-anchor=\"middle\">" +
                  Escape(title) + "</text>\n";
  for (double t : Ticks(lo, hi)) {
    const double px = x.Map(t);
    s += "<line class=\"grid\" x1=\"" + N(px) + "\" y1=\"" + N(kTop) + "\" x2=\"" + N(px) + "\" y2=\"" + N(height - kBottom) + "\"/>";
    s += "<text class=\"tick\" x=\"" + N(px) + "\" y=\"" + N(height - kBottom + 14) + "\" text-anchor=\"middle\">" + G(t) + "</text>\n";
  }
  s += "<text class=\"lbl\" x=\"" + N((left + kW - kRight) / 2) + "\" y=\"" + N(height - 8) + "\" text-anchor=\"middle\">" +
       Escape(x_label) + "</text>\n";
  for (size_t i = 0; i < bars.size(); ++i) {
    const Bar& b = bars[i];
    const double y = kTop + row * i;
    s += "<text class=\"tick\" x=\"" + N(left - 6) + "\" y=\"" + N(y + row * 0.65) + "\" text-anchor=\"end\">" + Escape(b.label) + "</text>";
    if (!std::isfinite(b.value)) {
      s += "<text class=\"tick\" x=\"" + N(left + 4) + "\" y=\"" + N(y + row * 0.65) + "\">n/a</text>\n";
      continue;
    }
    const double x0 = x.Map(std::min(0.0, b.value)), x1 = x.Map(std::max(0.0, b.value));
    s += "<rect class=\"bar\" x=\"" + N(x0) + "\" y=\"" + N(y + row * 0.15) + "\" width=\"" + N(std::max(1.0, x1 - x0)) +
         "\" height=\"" + N(row * 0.7) + "\" fill=\"" + Colour(0) + "\"><title>" + Escape(b.tip.empty() ? b.label + ": " + G(b.value) : b.tip) +
         "</title></rect>";
    if (b.high > b.low)
      s += "<line class=\"whisker\" x1=\"" + N(x.Map(b.low)) + "\" y1=\"" + N(y + row / 2) + "\" x2=\"" + N(x.Map(b.high)) +
           "\" y2=\"" + N(y + row / 2) + "\"/>";
    s += "\n";
  }
  return s + Close();
}

void AppendHeatMap(std::string* out, const std::string& id, const std::string& title,
                   const std::vector<std::string>& names, const std::vector<std::vector<double>>& values) {
  const size_t n = names.size();
  if (!n) {
    *out += Empty(id, title, "no free coefficients");
    return;
  }
  const double label = 70, cell = std::max(6.0, std::min(24.0, 520.0 / n));
  const double size = label + cell * n + 20;
  std::string& s = *out;
  s += "<figure class=\"plot\" id=\"" + Escape(id) + "\" data-kind=\"heatmap\">\n<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 " +
                  N(size) + " " + N(size + 24) + "\" width=\"" + N(size) + "\" height=\"" + N(size + 24) + "\" role=\"img\">\n<title>" +
                  Escape(title) + "</title>\n<text class=\"t\" x=\"" + N(size / 2) + "\" y=\"16\" text-anchor=\"middle\">" +
                  Escape(title) + "</text>\n";
  const double top = 24 + label;
  // Every cell's position is one of n columns and n rows, and every name
  // is escaped: once each. A cell is then written in one piece.
  std::vector<std::string> xs(n), ys(n), escaped(n);
  for (size_t k = 0; k < n; ++k) xs[k] = N(label + cell * k), ys[k] = N(top + cell * k), escaped[k] = Escape(names[k]);
  const std::string side = N(cell);
  for (size_t i = 0; i < n; ++i) {
    if (cell >= 9) {
      s += "<text class=\"tick\" x=\"" + N(label - 3) + "\" y=\"" + N(top + cell * i + cell * 0.7) + "\" text-anchor=\"end\">" +
           escaped[i] + "</text>";
      s += "<text class=\"tick\" transform=\"translate(" + N(label + cell * i + cell * 0.7) + "," + N(top - 3) +
           ") rotate(-90)\">" + escaped[i] + "</text>\n";
    }
    for (size_t j = 0; j < n; ++j) {
      const double v = std::max(-1.0, std::min(1.0, values[i][j]));
      // Blue for negative, red for positive, white at zero.
      const int r = v < 0 ? static_cast<int>(255 * (1 + v)) : 255, b = v > 0 ? static_cast<int>(255 * (1 - v)) : 255;
      const int g = static_cast<int>(255 * (1 - std::fabs(v)));
      static const char kHex[] = "0123456789abcdef";
      const char colour[7] = {'#', kHex[r >> 4], kHex[r & 15], kHex[g >> 4], kHex[g & 15], kHex[b >> 4], kHex[b & 15]};
      // Written through a pointer into room made for the longest cell.
      const size_t at = s.size();
      s.resize(at + 160 + xs[j].size() + ys[i].size() + 2 * side.size() + escaped[i].size() + escaped[j].size());
      char* c = &s[at];
      auto put = [&c](const char* text, size_t n) {
        std::memcpy(c, text, n);
        c += n;
      };
      auto put_s = [&put](const std::string& text) { put(text.data(), text.size()); };
      put("<rect x=\"", 9), put_s(xs[j]), put("\" y=\"", 5), put_s(ys[i]);
      put("\" width=\"", 9), put_s(side), put("\" height=\"", 10), put_s(side);
      put("\" fill=\"", 8), put(colour, 7), put("\"><title>", 9), put_s(escaped[i]), put(" / ", 3);
      put_s(escaped[j]), put(": ", 2);
      c = PutG(c, values[i][j]);
      put("</title></rect>", 15);
      s.resize(static_cast<size_t>(c - s.data()));
    }
    s += "\n";
  }
  s += Close();
}

std::string HeatMap(const std::string& id, const std::string& title, const std::vector<std::string>& names,
                    const std::vector<std::vector<double>>& values) {
  std::string s;
  AppendHeatMap(&s, id, title, names, values);
  return s;
}

}  // namespace svg
}  // namespace incal
