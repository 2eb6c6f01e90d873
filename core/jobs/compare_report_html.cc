// report.html of a comparison: the ranked table, the variants' validation
// error histograms overlaid, the spread over folds and the information
// criteria, with each coverage warning beside its variant.
#include "jobs/compare_report_html.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "jobs/compare.h"
#include "outputs/html_page.h"
#include "outputs/svg_plot.h"

namespace incal {
namespace {

using html::Number;
using svg::Escape;

constexpr size_t kMaxOverlaid = 6;  // more histograms on one plot are unreadable

std::string Opt(std::optional<double> v, const char* fmt = "%.4f") { return v ? Number(*v, fmt) : ""; }

std::string Interval(const VariantOutcome& o) {
  if (!o.significance || !o.significance->criterion.value) return "";
  const Difference& d = o.significance->criterion;
  return Number(*d.value, "%+.4f") + (d.lo && d.hi ? " [" + Number(*d.lo, "%+.4f") + ", " + Number(*d.hi, "%+.4f") + "]" : "");
}
std::string Same(const VariantOutcome& o) {
  if (!o.significance) return "";
  return std::string(o.significance->same_as_best ? "same" : "<span class=\"bad\">worse</span>") +
         (o.significance->recommended ? ", <b>recommended</b>" : "");
}

std::string RankedTable(const Comparison& c, size_t d) {
  const CompareConfig& cfg = *c.config;
  std::vector<std::vector<std::string>> rows;
  for (size_t rank = 0; rank < c.ranking[d].size(); ++rank) {
    const VariantOutcome& o = c.outcomes[c.ranking[d][rank]];
    const ComparisonRow& r = o.summary;
    std::string notes;
    if (!o.ranked) notes += "<div class=\"bad\">not ranked: " + Escape(o.not_ranked_reason) + "</div>";
    if (!r.weak.empty()) {
      std::string w;
      for (const auto& n : r.weak) w += (w.empty() ? "" : ", ") + n;
      notes += "<div class=\"bad\">weak: " + Escape(w) + "</div>";
    }
    for (const auto& w : r.warnings) notes += "<div class=\"warn\">&#9888; " + Escape(w.text) + "</div>";
    rows.push_back({o.ranked ? std::to_string(rank + 1) : "&ndash;", Escape(cfg.variants[o.variant].name),
                    Escape(ToString(r.status)), Opt(r.coefficients, "%.0f"), Opt(r.Column(RankColumn::kValRmsInc)),
                    Opt(r.Column(RankColumn::kValRmsTf)), Opt(r.Column(RankColumn::kValRmsAzi)), Opt(r.Column(RankColumn::kValMaxAzi)),
                    Opt(r.Column(RankColumn::kFitRmsAzi)), Opt(r.aic, "%.1f"), Opt(r.bic, "%.1f"),
                    Opt(r.qc_pass_rate ? std::optional<double>(100 * *r.qc_pass_rate) : std::nullopt, "%.0f%%"),
                    Opt(r.time_ms, "%.1f"), Interval(o), Same(o), notes});
  }
  return html::Table("ranking",
                     {"rank", "variant", "status", "coefs", "val DEV rms", "val RB rms", "val AZIM rms", "val AZIM max",
                      "fit AZIM rms", "AIC", "BIC", "QC pass", "ms",
                      "&Delta; " + Escape(ToString(c.significance[d].criterion)) + " [interval]", "same as best",
                      "warnings and reasons"},
                     rows);
}

// Each ranked variant's difference from the best, its interval as the whisker.
std::string Differences(const Comparison& c, size_t d) {
  const DatasetSignificance& g = c.significance[d];
  char level[16];
  std::snprintf(level, sizeof level, "%g%%", 100 * c.config->significance.level);
  if (!g.assessed) return "<p class=\"note\">Significance not assessed: " + Escape(g.why_not) + ".</p>\n";
  std::vector<svg::Bar> bars;
  for (size_t idx : c.ranking[d]) {
    const VariantOutcome& o = c.outcomes[idx];
    if (!o.significance || !o.significance->criterion.value) continue;
    const Difference& diff = o.significance->criterion;
    svg::Bar b;
    b.label = c.config->variants[o.variant].name;
    b.value = *diff.value;
    b.low = diff.lo ? *diff.lo : b.value;
    b.high = diff.hi ? *diff.hi : b.value;
    b.tip = b.label + ": " + Number(b.value, "%+.5f") + " deg [" + Number(b.low, "%+.5f") + ", " + Number(b.high, "%+.5f") +
            "]" + (o.significance->same_as_best ? ", the same as the best" : ", worse than the best") +
            (o.significance->recommended ? ", recommended" : "");
    bars.push_back(b);
  }
  return "<p><b>Recommended:</b> " + Escape(g.reason) + ". Intervals: " + level + " paired bootstrap over " +
         std::to_string(g.units) + " held-out " + Escape(g.unit) + "s, " +
         std::to_string(c.config->significance.resamples) + " resamples, seed " +
         std::to_string(c.config->significance.seed) + ".</p>\n<div class=\"plots\">\n" +
         svg::Bars("significance-" + std::to_string(d),
                   "Difference from the best in " + std::string(ToString(g.criterion)) + " (whisker: " + level +
                       " interval)",
                   std::string(ToString(g.criterion)) + " minus the best's (deg)", bars) +
         "</div>\n";
}

std::string Histograms(const Comparison& c, size_t d) {
  const bool mag = !c.datasets[d]->raw_b.empty();
  const char* titles[] = {"Validation DEV errors", "Validation RB errors", "Validation AZIM errors"};
  const char* ids[] = {"inc", "tf", "azi"};
  std::string s;
  for (int a = 0; a < (mag ? 3 : 2); ++a) {
    std::vector<svg::Series> series;
    for (size_t idx : c.ranking[d]) {
      const VariantOutcome& o = c.outcomes[idx];
      if (series.size() == kMaxOverlaid) break;
      svg::Series se{c.config->variants[o.variant].name, {}};
      for (const auto& e : o.validation_errors) {
        if (!e) continue;
        if (a == 0) se.values.push_back(e->d_inc);
        else if (!e->excluded && (a == 1 ? e->d_tf : e->d_azi)) se.values.push_back(*(a == 1 ? e->d_tf : e->d_azi));
      }
      if (!se.values.empty()) series.push_back(std::move(se));
    }
    if (series.empty()) continue;
    s += svg::Histogram("hist-" + std::to_string(d) + "-" + ids[a], titles[a], "error (deg)", series);
  }
  return s.empty() ? "<p>No validation stations: nothing held out.</p>\n" : "<div class=\"plots\">\n" + s + "</div>\n";
}

std::string FoldSpread(const Comparison& c, size_t d) {
  const RankColumn col = IsValidationColumn(c.config->rank_by) ? c.config->rank_by : RankColumn::kValRmsAzi;
  const std::string col_name = ToString(col);
  std::vector<svg::Bar> bars;
  for (size_t idx : c.ranking[d]) {
    const VariantOutcome& o = c.outcomes[idx];
    svg::Bar b;
    b.label = c.config->variants[o.variant].name;
    const auto v = o.summary.Column(col);
    b.value = v ? *v : NAN;
    b.low = b.high = b.value;
    std::string tip = b.label + ": " + col_name + " " + (v ? Number(*v) : "n/a");
    bool first = true;
    for (const auto& f : o.folds) {
      const auto fv = f.Column(col);
      if (!fv) continue;
      if (first) b.low = b.high = *fv, first = false;
      b.low = std::min(b.low, *fv), b.high = std::max(b.high, *fv);
      tip += "; fold " + f.fold + " " + Number(*fv);
    }
    b.tip = tip;
    bars.push_back(b);
  }
  std::vector<svg::Bar> bic;
  for (size_t idx : c.ranking[d]) {
    const VariantOutcome& o = c.outcomes[idx];
    svg::Bar b;
    b.label = c.config->variants[o.variant].name;
    b.value = o.summary.bic ? *o.summary.bic : NAN;
    b.low = b.high = b.value;
    b.tip = b.label + ": BIC " + Opt(o.summary.bic, "%.1f") + ", AIC " + Opt(o.summary.aic, "%.1f");
    bic.push_back(b);
  }
  return "<div class=\"plots\">\n" +
         svg::Bars("folds-" + std::to_string(d), col_name + " (summary; whisker: spread over folds)", col_name + " (deg)", bars) +
         svg::Bars("bic-" + std::to_string(d), "BIC of the fit of all stations (smaller is better)", "BIC", bic) +
         "</div>\n";
}

}  // namespace

std::string ComparisonReportHtml(const Comparison& c) {
  const CompareConfig& cfg = *c.config;
  std::string body = "<h1>incal comparison</h1>\n<p>Config " + Escape(cfg.path) + ", base " + Escape(cfg.base_path) +
                     ". Validation: <b>" + ToString(cfg.validation.kind) + "</b>" +
                     (cfg.validation.LeavesPositionsOut()
                          ? " (whole stand positions are held out, so these numbers show how each model extrapolates)"
                          : " (validation stations share the fit's stand positions: extrapolation is not tested)") +
                     ". Ranked by <code>" + Escape(ToString(cfg.rank_by)) +
                     "</code>, smaller is better; only variants whose every fit converged are ranked. Angles in "
                     "degrees. AIC and BIC: Gaussian likelihood with one noise variance per triad estimated from the "
                     "fit stations' residuals.</p>\n";
  for (size_t d = 0; d < c.ranking.size(); ++d) {
    body += "<h2>" + Escape(c.datasets[d]->path) + "</h2>\n<p class=\"note\">" + std::to_string(c.datasets[d]->size()) +
            " stations, " + std::to_string(c.folds[d].size()) + " fold(s).</p>\n";
    body += RankedTable(c, d) + Differences(c, d) + Histograms(c, d) + FoldSpread(c, d);
  }
  return html::Page("incal comparison", std::move(body));
}

}  // namespace incal
