#include "certificate/certificate_html.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "incal/version.h"
#include "outputs/html_page.h"
#include "outputs/svg_plot.h"

namespace incal {
namespace {

using html::Number;
using svg::Escape;

// Sized for the smaller of A4 and Letter less the margins: 190 x 259 mm.
constexpr const char* kStyle =
    "@page{margin:10mm}\n"
    "body{font-family:sans-serif;font-size:7.5pt;color:#111;margin:0 auto;max-width:190mm}\n"
    "h1{font-size:13pt;margin:0 0 1.5mm}h2{font-size:8.5pt;margin:2mm 0 0.8mm;border-bottom:1px solid #999}\n"
    ".verdict{font-size:12pt;font-weight:bold;padding:1.5mm 3mm;margin:1mm 0}\n"
    ".pass{background:#e3f4e1;border:1px solid #3a7d32}.fail{background:#fde0dc;border:1px solid #b00}\n"
    "table{border-collapse:collapse;width:100%}th,td{border:1px solid #bbb;padding:0.15mm 1.2mm;text-align:right}\n"
    "th{background:#eee}td:first-child,th:first-child{text-align:left}\n"
    "table.record td{text-align:left}table.record td:first-child{width:28mm;color:#444}\n"
    ".mono{font-family:monospace;font-size:6.5pt}.row{display:flex;gap:4mm}.row>div{flex:1}\n"
    ".coefficients{columns:4;column-gap:3mm;font-size:6.3pt}.coefficients div{break-inside:avoid}\n"
    ".note{color:#444;font-size:7pt}svg text{font-family:sans-serif;font-size:9px}\n";

std::string Figure(const std::optional<double>& v, const char* fmt = "%.3g") { return v ? Number(*v, fmt) : ""; }

std::string Record(const Certificate& c, const FitResult& r) {
  const ToolMetadata& t = r.config.tool;
  const ReferenceField& f = r.evaluation.reference;
  auto row = [](const std::string& k, const std::string& v) { return std::vector<std::string>{k, v}; };
  const std::vector<std::vector<std::string>> rows = {
      row("tool", Escape(t.serial + (t.type.empty() ? "" : " (" + t.type + ")"))),
      row("stand", Escape(t.stand + (r.config.certificate.location.empty() ? "" : ", " + r.config.certificate.location)) +
                       ": G " + Number(f.gravity) + ", B " + Number(f.field_nT, "%.6g") + " nT, dip " +
                       Number(f.dip_deg) + "°"),
      row("date, operator", Escape(t.date + (t.operator_name.empty() ? "" : ", " + t.operator_name))),
      row("tool code", Escape(c.tool_code.name + " (" + c.tool_code.source + ")")),
      row("criterion", "a term passes when |estimate| + " + Number(c.z, "%.3f") + " σ (" +
                           Number(100 * c.bound_level, "%.4g") + "% bound) is within " +
                           Number(c.fraction, "%.3g") + " × its 1σ, or its own tolerance"),
      row("model", Escape(r.model->name()) + ", " + std::to_string(c.validation_stations) + " validation stations (" +
                       Escape(c.validation) + ")"),
      row("SHA-256", "<span class=\"mono\">config " + c.config_sha256 + "<br>data " + c.data_sha256 +
                         "<br>coefficients " + c.coefficients_sha256 + "</span>")};
  return html::Table("record", {"record", "incal " INCAL_VERSION}, rows);
}

std::string Terms(const Certificate& c) {
  std::vector<std::vector<std::string>> rows;
  for (const CertificateTerm& t : c.terms) {
    const bool fail = t.verdict == TermVerdict::kFail;
    rows.push_back({std::string(t.term->name) + " <span class=\"note\">" + t.term->what + "</span>",
                    Figure(t.estimate) + (t.sigma ? " ± " + Figure(t.sigma, "%.2g") : ""), Figure(t.bound),
                    Figure(t.tolerance), t.term->unit,
                    std::string(fail ? "<b style=\"color:#b00\">" : "") + ToString(t.verdict) + (fail ? "</b>" : "")});
  }
  return html::Table("terms", {"term", "estimate ± σ", "bound", "tolerance", "unit", "verdict"}, rows);
}

// Largest 1-sigma over azimuth at each inclination, tool and tool code.
struct Curve {
  std::vector<double> inc, tool_inc, code_inc, tool_azi, code_azi;
};
Curve MaxOverAzimuth(const Certificate& c) {
  Curve k;
  for (size_t i = 0; i < c.budget_uncertainty.size(); ++i) {
    const AttitudeUncertainty& b = c.budget_uncertainty[i];
    const AttitudeUncertainty* t = i < c.tool_uncertainty.size() ? &c.tool_uncertainty[i] : nullptr;
    if (k.inc.empty() || k.inc.back() != b.inc_deg) {
      k.inc.push_back(b.inc_deg);
      for (auto* v : {&k.tool_inc, &k.code_inc, &k.tool_azi, &k.code_azi}) v->push_back(0);
    }
    k.code_inc.back() = std::max(k.code_inc.back(), b.inc_sigma_deg);
    k.code_azi.back() = b.azi_sigma_deg ? std::max(k.code_azi.back(), *b.azi_sigma_deg) : NAN;
    if (t) k.tool_inc.back() = std::max(k.tool_inc.back(), t->inc_sigma_deg);
    if (t) k.tool_azi.back() = t->azi_sigma_deg ? std::max(k.tool_azi.back(), *t->azi_sigma_deg) : NAN;
  }
  return k;
}

std::string Chart(const Curve& k) {
  double top = 0;
  for (const auto* v : {&k.tool_inc, &k.code_inc, &k.tool_azi, &k.code_azi})
    for (double e : *v)
      if (e > top) top = e;
  top = top > 0 ? top * 1.1 : 1;
  const double w = 330, h = 150, l = 36, b = 20;
  auto x = [&](double inc) { return l + (w - l - 8) * inc / 90; };
  auto y = [&](double s) { return h - b - (h - b - 6) * s / top; };
  std::string s = "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 330 150\" width=\"70mm\" role=\"img\">\n";
  s += "<rect x=\"" + Number(l) + "\" y=\"6\" width=\"" + Number(w - l - 8) + "\" height=\"" + Number(h - b - 6) +
       "\" fill=\"none\" stroke=\"#888\"/>\n";
  for (double inc : {0.0, 30.0, 60.0, 90.0})
    s += "<text x=\"" + Number(x(inc)) + "\" y=\"" + Number(h - 8) + "\" text-anchor=\"middle\">" + Number(inc) + "</text>\n";
  for (double f : {0.0, 0.5, 1.0})
    s += "<text x=\"" + Number(l - 3) + "\" y=\"" + Number(y(f * top / 1.1) + 3) + "\" text-anchor=\"end\">" +
         Number(f * top / 1.1, "%.2g") + "</text>\n";
  s += "<text x=\"" + Number(w / 2) + "\" y=\"" + Number(h) + "\" text-anchor=\"middle\">inclination (deg)</text>\n";
  const struct {
    const std::vector<double>* v;
    const char* colour;
    const char* dash;
  } lines[] = {{&k.tool_azi, svg::Colour(0), ""}, {&k.code_azi, svg::Colour(0), "4 3"},
               {&k.tool_inc, svg::Colour(1), ""}, {&k.code_inc, svg::Colour(1), "4 3"}};
  for (const auto& line : lines) {
    std::string pts;
    for (size_t i = 0; i < k.inc.size(); ++i)  // azimuth is undefined at vertical
      if (std::isfinite((*line.v)[i])) pts += Number(x(k.inc[i])) + "," + Number(y((*line.v)[i])) + " ";
    s += "<polyline fill=\"none\" stroke=\"" + std::string(line.colour) + "\" stroke-width=\"1.6\" stroke-dasharray=\"" +
         line.dash + "\" points=\"" + pts + "\"/>\n";
  }
  return s + "</svg>\n";
}

std::string UncertaintySection(const Certificate& c) {
  const Curve k = MaxOverAzimuth(c);
  double tool = 0, code = 0, at = 0;
  for (size_t i = 0; i < k.inc.size(); ++i)
    if (k.tool_azi[i] > tool) tool = k.tool_azi[i], code = k.code_azi[i], at = k.inc[i];
  std::string s = "<h2>Survey uncertainty (1σ, largest over azimuth, RMS over toolface)</h2>\n";
  if (!c.tool_uncertainty.empty())
    s += "<p>This tool adds at most <b>" + Number(tool, "%.3f") + "°</b> of azimuth uncertainty (at inclination " +
         Number(at) + "°), where the tool code budgets " + Number(code, "%.3f") + "°.</p>\n";
  s += "<div class=\"row\"><div>" + Chart(k) + "</div><div class=\"note\"><p><span style=\"color:" +
       std::string(svg::Colour(0)) + "\">━ azimuth</span>, <span style=\"color:" + svg::Colour(1) +
       "\">━ inclination</span>; solid: this tool (each term at its bound); dashed: the tool code.</p></div></div>\n";
  return s;
}

std::string QcBands(const Certificate& c) {
  std::vector<std::vector<std::string>> rows;
  for (size_t i = 0; i < c.qc_bands.size();) {  // one row per inclination: the range over azimuth and toolface
    const double inc = c.qc_bands[i].inc_deg;
    FieldSigmas lo = c.qc_bands[i].low, hi = c.qc_bands[i].high;
    for (; i < c.qc_bands.size() && c.qc_bands[i].inc_deg == inc; ++i) {
      lo = {std::min(lo.g_total, c.qc_bands[i].low.g_total), std::min(lo.b_total, c.qc_bands[i].low.b_total),
            std::min(lo.dip_deg, c.qc_bands[i].low.dip_deg)};
      hi = {std::max(hi.g_total, c.qc_bands[i].high.g_total), std::max(hi.b_total, c.qc_bands[i].high.b_total),
            std::max(hi.dip_deg, c.qc_bands[i].high.dip_deg)};
    }
    rows.push_back({Number(inc), Number(lo.g_total, "%.4f") + "–" + Number(hi.g_total, "%.4f"),
                    Number(lo.b_total, "%.0f") + "–" + Number(hi.b_total, "%.0f"),
                    Number(lo.dip_deg, "%.3f") + "–" + Number(hi.dip_deg, "%.3f")});
  }
  return "<h2>Field-QC bands the tool code implies (3σ, over azimuth and toolface)</h2>\n" +
         html::Table("bands", {"inclination (deg)", "|G| (m/s²)", "|B| (nT)", "dip (deg)"}, rows);
}

std::string Validation(const Certificate& c, const FitResult& r) {
  const AngleErrorStats& a = r.evaluation.after_holdout;
  std::vector<std::vector<std::string>> rows;
  for (const auto& [name, s] : {std::pair<const char*, const SummaryStats*>{"DEV (inc)", &a.inc}, {"RB (tf)", &a.tf},
                                {"AZIM (azi)", &a.azi}})
    rows.push_back({name, std::to_string(s->n), Number(s->rms, "%.4f"), Number(s->max_abs, "%.4f")});
  return "<h2>Validation stations after calibration (deg)</h2>\n" +
         html::Table("validation", {"angle", "n", "rms", "max |error|"}, rows) + "<p class=\"note\">field QC: " +
         std::to_string(c.qc.outside) + " of " + std::to_string(c.qc.stations) +
         " stations outside their bands" + (c.qc.worst.empty() ? "" : "; worst " + Escape(c.qc.worst)) + "</p>\n";
}

// At most kPageCoefficients, so that the page stays one page; the rest are
// in coefficients.yaml beside it.
constexpr size_t kPageCoefficients = 64;

std::string Coefficients(const FitResult& r) {
  std::string s = "<h2>Coefficients (value ± σ)</h2>\n<div class=\"coefficients\">\n";
  size_t shown = 0, all = 0;
  for (const CoefficientReport& k : r.coefficients) {
    if (k.unused) continue;
    if (++all > kPageCoefficients) continue;
    ++shown;
    s += "<div>" + Escape(k.name) + " " + Number(k.value, "%.7g") +
         (k.sigma ? " ± " + Number(*k.sigma, "%.2g") : k.fixed ? " (fixed)" : "") + " " + Escape(k.unit) + "</div>\n";
  }
  s += "</div>\n";
  if (shown < all)
    s += "<p class=\"note\">" + std::to_string(shown) + " of " + std::to_string(all) +
         " coefficients shown; all of them, with their sigmas, are in coefficients.yaml.</p>\n";
  return s;
}

// What failed: the terms by name (their figures are in the table), the
// field QC and anything else in full, then the notes, small.
std::string Failures(const Certificate& c) {
  std::string terms, rest;
  for (const std::string& f : c.failed) {
    const std::string name = f.substr(0, f.find(':'));
    if (FindSensorTerm(name)) terms += (terms.empty() ? "" : ", ") + name;
    else rest += "<div>failed: " + Escape(f) + "</div>\n";
  }
  std::string s;
  if (!terms.empty()) s += "<div>failed: " + terms + " (bound beyond tolerance: see the table)</div>\n";
  s += rest;
  for (const std::string& n : c.notes) s += "<div class=\"note\">note: " + Escape(n) + "</div>\n";
  return s;
}

}  // namespace

std::string CertificateHtml(const Certificate& c, const FitResult& r) {
  std::string s = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>Calibration certificate " +
                  Escape(r.config.tool.serial) + "</title>\n<style>\n" + kStyle + "</style>\n</head>\n<body>\n";
  s += "<h1>Calibration certificate</h1>\n<div class=\"verdict " + std::string(c.pass() ? "pass" : "fail") + "\">" +
       (c.pass() ? "PASS" : "FAIL") + ": " + Escape(c.tool_code.name) + "</div>\n";
  s += Failures(c);
  s += Record(c, r) + "<h2>Residual sensor errors on the validation stations</h2>\n" + Terms(c);
  s += UncertaintySection(c) + "<div class=\"row\"><div>" + QcBands(c) + "</div><div>" + Validation(c, r) +
       "</div></div>\n" + Coefficients(r);
  return s + "</body>\n</html>\n";
}

}  // namespace incal
