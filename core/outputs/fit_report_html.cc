// report.html of a fit: the numbers of report.json a person reads, and the
// founding paper's before/after error histograms.
#include "outputs/fit_report_html.h"

#include <algorithm>
#include <cmath>

#include "base/number_text.h"
#include "outputs/html_page.h"
#include "outputs/svg_plot.h"
#include "plugin_host/coefficient_units.h"

namespace incal {
namespace {

using html::Number;
using svg::Escape;

// Normalised residuals above this are labelled: 99.9% of a chi(3) lies below 4.0.
constexpr double kFlagLevel = 4.0;

std::string StatCells(const SummaryStats& s) {
  if (!s.n) return "<td></td><td></td><td></td><td>" + std::to_string(s.excluded) + "</td>";
  return "<td>" + Number(s.mean) + "</td><td>" + Number(s.rms) + "</td><td>" + Number(s.max_abs) + "</td><td>" +
         std::to_string(s.excluded) + "</td>";
}

std::string AngleTable(const FitResult& r, bool mag) {
  std::string s =
      "<table class=\"angles\">\n<thead><tr><th>set</th><th>angle</th><th>n</th><th>before mean</th><th>before rms</th>"
      "<th>before max |err|</th><th>excl.</th><th>after mean</th><th>after rms</th><th>after max |err|</th><th>excl.</th>"
      "</tr></thead>\n<tbody>\n";
  for (int h = 0; h < 2; ++h) {
    const AngleErrorStats& b = h ? r.evaluation.before_holdout : r.evaluation.before_fit;
    const AngleErrorStats& a = h ? r.evaluation.after_holdout : r.evaluation.after_fit;
    const struct {
      const char* name;
      const SummaryStats &before, &after;
    } rows[] = {{"DEV (inc)", b.inc, a.inc}, {"RB (tf)", b.tf, a.tf}, {"AZIM (azi)", b.azi, a.azi}};
    for (int k = 0; k < (mag ? 3 : 2); ++k) {
      if (!rows[k].after.n && !rows[k].before.n) continue;
      s += std::string("<tr><td>") + (h ? "holdout" : "fit") + "</td><td>" + rows[k].name + "</td><td>" +
           std::to_string(rows[k].after.n) + "</td>" + StatCells(rows[k].before) + StatCells(rows[k].after) + "</tr>\n";
    }
  }
  return s + "</tbody>\n</table>\n";
}

std::vector<double> Values(const std::vector<StationErrors>& e, int angle) {
  std::vector<double> v;
  v.reserve(e.size());
  for (const auto& x : e) {
    if (angle == 0) {
      v.push_back(x.d_inc);
      continue;
    }
    if (x.excluded) continue;
    const std::optional<double> a = angle == 1 ? x.d_tf : x.d_azi;
    if (a) v.push_back(*a);
  }
  return v;
}

void AngleHistograms(const FitResult& r, bool mag, std::string* s) {
  *s += "<h2>Angle errors before and after</h2>\n<div class=\"plots\">\n";
  const char* names[] = {"DEV (inclination) error, deg", "RB (toolface) error, deg", "AZIM (azimuth) error, deg"};
  const char* ids[] = {"hist-inc", "hist-tf", "hist-azi"};
  for (int a = 0; a < (mag ? 3 : 2); ++a) {
    std::vector<svg::Series> series(2);  // moved in: an initializer list would copy the values
    series[0] = {"before", Values(r.evaluation.before_errors, a)};
    series[1] = {"after", Values(r.evaluation.after.errors, a)};
    svg::AppendHistogram(s, ids[a], names[a], "error (deg)", series);
  }
  *s += "</div>\n";
}

// Each plotted station's hover text, once for its six points.
std::vector<std::string> StationHoverTexts(const FitResult& r, size_t stride) {
  const Dataset& d = *r.data;
  std::vector<std::string> where;
  where.reserve(d.size() / stride + 1);
  for (size_t st = 0; st < d.size(); st += stride) {
    std::string w = d.station[st];
    if (r.prepared.is_holdout[st]) w += " (holdout)";
    w += " inc ";
    AppendG(&w, d.angles[st].inc_deg, 6);
    w += " tf ";
    AppendG(&w, d.angles[st].tf_deg, 6);
    w += " azi ";
    AppendG(&w, d.angles[st].azi_deg, 6);
    where.push_back(std::move(w));
  }
  return where;
}

void ErrorsAgainstStandPosition(const FitResult& r, bool mag, std::string* s) {
  const Dataset& d = *r.data;
  *s += "<h2>Errors after calibration against stand position</h2>\n<div class=\"plots\">\n";
  const size_t stride = svg::ScatterStride(d.size());
  const std::vector<std::string> where = StationHoverTexts(r, stride);
  for (int x_axis = 0; x_axis < 2; ++x_axis) {
    std::vector<svg::PointSeries> series = {{"DEV", {}}, {"RB", {}}};
    if (mag) series.push_back({"AZIM", {}});
    for (auto& se : series) se.points.reserve(where.size());
    for (size_t st = 0; st < d.size(); st += stride) {
      const StationErrors& e = r.evaluation.after.errors[st];
      const double x = x_axis == 0 ? d.angles[st].inc_deg : WrapDegrees360(d.angles[st].tf_deg);
      auto point = [&](double y, const char* what) {
        svg::Point p;
        p.x = x, p.y = y;
        p.where = &where[st / stride], p.what = what, p.value = y, p.unit = " deg";
        return p;
      };
      series[0].points.push_back(point(e.d_inc, ": DEV error "));
      if (!e.excluded && e.d_tf) series[1].points.push_back(point(*e.d_tf, ": RB error "));
      if (mag && !e.excluded && e.d_azi) series[2].points.push_back(point(*e.d_azi, ": AZIM error "));
    }
    svg::AppendScatter(s, x_axis == 0 ? "err-vs-inc" : "err-vs-tf",
                       svg::ThinnedTitle(x_axis == 0 ? "Error against inclination" : "Error against toolface", stride),
                       x_axis == 0 ? "stand inclination (deg)" : "stand toolface (deg)", "error (deg)", series);
  }
  *s += "</div>\n";
}

void NormalisedResiduals(const FitResult& r, std::string* s) {
  if (r.evaluation.normalised_g.empty() && r.evaluation.normalised_b.empty()) return;
  const Dataset& d = *r.data;
  const size_t stride = svg::ScatterStride(d.size());
  std::vector<std::string> named;  // the plotted stations' ids
  named.reserve(d.size() / stride + 1);
  for (size_t st = 0; st < d.size(); st += stride)
    named.push_back(d.station[st] + (r.prepared.is_holdout[st] ? " (holdout)" : ""));
  std::vector<svg::PointSeries> series;
  for (int t = 0; t < 2; ++t) {
    const std::vector<float>& v = t == 0 ? r.evaluation.normalised_g : r.evaluation.normalised_b;
    if (v.empty()) continue;
    svg::PointSeries ps{t == 0 ? "accelerometer" : "magnetometer", {}};
    for (size_t st = 0; st < v.size(); ++st) {
      const bool flagged = v[st] > kFlagLevel;
      if (st % stride != 0 && !flagged) continue;
      svg::Point p;
      p.x = static_cast<double>(st + 1), p.y = v[st];
      if (st % stride == 0) {
        p.where = &named[st / stride], p.what = ": ", p.value = v[st], p.digits = 3, p.unit = " sigma";
      } else {
        p.tip =
            d.station[st] + (r.prepared.is_holdout[st] ? " (holdout)" : "") + ": " + Number(v[st], "%.3g") + " sigma";
      }
      if (flagged) p.label = d.station[st];
      ps.points.push_back(std::move(p));
    }
    series.push_back(std::move(ps));
  }
  *s += "<h2>Normalised residual per station</h2>\n<p class=\"note\">|corrected &minus; reference| per triad in noise "
        "sigmas; clean data follow a chi distribution with 3 degrees of freedom (99.9% below 4, the dashed line). "
        "Stations above it are labelled.</p>\n<div class=\"plots\">\n";
  svg::AppendScatter(s, "normalised-residuals", svg::ThinnedTitle("Normalised residual per station", stride),
                     "station (row order)", "residual (noise sigmas)", series, kFlagLevel);
  *s += "</div>\n";
}

// Appended to *out (reserved for the plots' points: the report is mostly
// these, and a string grown by doubling is copied many times over).
void Plots(const FitResult& r, bool mag, std::string* out) {
  out->reserve(out->size() + 64 * 1024 + std::min<size_t>(r.data->size(), 2 * svg::kMaxScatterPoints) * 1400);
  AngleHistograms(r, mag, out);
  ErrorsAgainstStandPosition(r, mag, out);
  NormalisedResiduals(r, out);
}

std::string CoefficientsSection(const FitResult& r) {
  std::vector<std::vector<std::string>> rows;
  for (const auto& c : r.coefficients) {
    const auto vs = c.ValueOverSigma();
    std::string note = c.fixed ? "fixed" : "";
    if (c.weak) note += (note.empty() ? "weak: " : "; weak: ") + Escape(c.weak_reason);
    rows.push_back({Escape(c.name), Escape(ToString(c.group)), Number(c.value, "%.6g"), c.sigma ? Number(*c.sigma, "%.3g") : "",
                    Escape(c.unit), vs ? Number(*vs, "%.3g") : "", note});
  }
  return "<h2>Coefficients</h2>\n" +
         html::Table("coefficients", {"name", "group", "value", "sigma", "unit", "|value|/sigma", "note"}, rows);
}

void CorrelationMap(const FitResult& r, std::string* out) {
  const Eigen::MatrixXd& c = r.assessment.uncertainty.covariance;
  const size_t n = r.assessment.free_names.size();
  if (!r.assessment.uncertainty.valid || static_cast<size_t>(c.rows()) != n || n == 0) {
    *out += "<h2>Correlations</h2>\n<p>No covariance: the fit is rank-deficient or has no free coefficients.</p>\n";
    return;
  }
  std::vector<std::vector<double>> m(n, std::vector<double>(n));
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < n; ++j) {
      const double den = std::sqrt(c(i, i) * c(j, j));
      m[i][j] = den > 0 ? c(i, j) / den : 0;
    }
  *out += "<h2>Correlations</h2>\n<div class=\"plots\">\n";
  svg::AppendHeatMap(out, "correlation", "Correlation of the free coefficients (blue -1, red +1)",
                     r.assessment.free_names, m);
  *out += "</div>\n";
}

}  // namespace

std::string FitReportHtml(const FitResult& r) {
  const bool mag = r.evaluation.after.magnetic;
  const std::string status_class = r.status == FitStatus::kConverged ? "good" : "bad";
  // Built in place: the head first, then each part appended (a report of
  // many stations is not copied again into a page around it).
  std::string body = html::PageHead("incal fit: " + r.model->name());
  body += "<h1>incal fit: " + Escape(r.model->name()) + " with " + Escape(r.prepared.solver) + "</h1>\n";
  std::vector<std::vector<std::string>> rows = {
      {"status", "<span class=\"" + status_class + "\">" + Escape(ToString(r.status)) + "</span>" +
                     Escape(r.status_message.rfind(ToString(r.status), 0) == 0
                                ? r.status_message.substr(std::string(ToString(r.status)).size())
                                : ": " + r.status_message)},
      {"dataset", Escape(r.data->path)},
      {"stations",
       std::to_string(r.prepared.fit_stations) + " fit, " + std::to_string(r.prepared.holdout_stations) + " held out"},
      {"strategy", Escape(ToString(r.config.strategy))},
      {"coefficients",
       std::to_string(r.assessment.free_names.size()) + " free of " + std::to_string(r.coefficients.size())},
      {"iterations", std::to_string(r.solve.iterations)},
      {"cost", Number(r.solve.cost_initial, "%.6g") + " &rarr; " + Number(r.solve.cost_final, "%.6g")},
      {"residual rms per component",
       "gravity " + Number(r.evaluation.residual_rms_gravity) + " " + Escape(GravityUnit(r.config.reference)) +
           (mag ? ", magnetic " + Number(r.evaluation.residual_rms_magnetic) + " nT" : "")},
      {"identifiability", "rank " + std::to_string(r.assessment.identifiability.rank) + " of " +
                              std::to_string(r.assessment.free_names.size()) + ", condition " +
                              Number(r.assessment.identifiability.condition, "%.3g")},
  };
  if (!r.config.tool.serial.empty()) rows.insert(rows.begin() + 1, {"tool serial", Escape(r.config.tool.serial)});
  body += "<h2>Summary</h2>\n" + html::Table("summary", {"item", "value"}, rows);
  body += "<h2>Angle errors (deg)</h2>\n<p class=\"note\">RB and AZIM leave out stations within " +
          Number(r.config.min_inclination_deg, "%g") + " deg of vertical (the excl. columns).</p>\n" + AngleTable(r, mag);
  if (r.data->has_angles && !r.evaluation.after.errors.empty()) Plots(r, mag, &body);
  body += CoefficientsSection(r);
  CorrelationMap(r, &body);
  html::EndPage(&body);
  return body;
}

}  // namespace incal
