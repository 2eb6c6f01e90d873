#include "outputs/fit_summary_text.h"

#include <cstdarg>
#include <cstdio>

#include "incal/version.h"
#include "plugin_host/coefficient_units.h"
#include "outputs/rate_series_outputs.h"

namespace incal {
namespace {

// Appends printf-formatted text of any length (a fixed buffer cut long
// status messages, and the line after them, short).
void Appendf(std::string* s, const char* format, ...) __attribute__((format(printf, 2, 3)));
void Appendf(std::string* s, const char* format, ...) {
  va_list args, again;
  va_start(args, format);
  va_copy(again, args);
  const int n = std::vsnprintf(nullptr, 0, format, args);
  va_end(args);
  if (n > 0) {
    const size_t at = s->size();
    s->resize(at + n + 1);
    std::vsnprintf(&(*s)[at], n + 1, format, again);
    s->resize(at + n);
  }
  va_end(again);
}

bool HasMagnetic(const FitResult& r) { return r.model->UsesTriad(INCAL_TRIAD_MAGNETIC); }
bool HasGravity(const FitResult& r) { return (r.prepared.triads & INCAL_TRIAD_BIT(INCAL_TRIAD_GRAVITY)) != 0; }

void Header(const FitResult& r, std::string* s) {
  Appendf(s, "incal %s fit: model %s, solver %s, %zu fit + %zu held-out stations\n", INCAL_VERSION,
          r.model->name().c_str(), r.prepared.solver.c_str(), r.prepared.fit_stations, r.prepared.holdout_stations);
  Appendf(s, "status: %s (%s)\niterations %d, cost %.6g -> %.6g\n", ToString(r.status), r.status_message.c_str(),
          r.solve.iterations, r.solve.cost_initial, r.solve.cost_final);
}

void ErrorLine(const char* set, const char* angle, const SummaryStats& b, const SummaryStats& a, std::string* s) {
  if (b.n == 0 && a.n == 0) return;
  Appendf(s, "  %-8s %-10s (n=%4zu)  %10.4f  %10.4f      %10.4f  %10.4f\n", set, angle, a.n, b.rms, b.max_abs, a.rms,
          a.max_abs);
}

// Angles need the stand's angles and an accelerometer; without either, the
// field errors are what the fit can be judged by.
void ErrorTable(const FitResult& r, std::string* s) {
  const bool mag = HasMagnetic(r), grav = HasGravity(r);
  const bool angles = r.evaluation.after_fit.inc.n + r.evaluation.after_holdout.inc.n + r.evaluation.before_fit.inc.n +
                          r.evaluation.before_holdout.inc.n >
                      0;
  if (angles) {
    *s += "\nangle errors (deg)             before: rms   max |err|     after: rms   max |err|\n";
    for (int h = 0; h < 2; ++h) {
      const AngleErrorStats& b = h ? r.evaluation.before_holdout : r.evaluation.before_fit;
      const AngleErrorStats& a = h ? r.evaluation.after_holdout : r.evaluation.after_fit;
      const char* set = h ? "holdout" : "fit";
      ErrorLine(set, "DEV  (inc)", b.inc, a.inc, s);
      ErrorLine(set, "RB   (tf)", b.tf, a.tf, s);
      if (mag) ErrorLine(set, "AZIM (azi)", b.azi, a.azi, s);
    }
    Appendf(s, "  (RB and AZIM exclude %zu fit stations within %.1f deg of vertical)\n",
            r.evaluation.after_fit.tf.excluded, r.config.min_inclination_deg);
    return;
  }
  const std::string gu = GravityUnit(r.config.reference);
  *s += "\nfield errors, all stations     before: rms   max |err|     after: rms   max |err|\n";
  if (grav)
    ErrorLine("|G| - G", ("(" + gu + ")").c_str(), r.evaluation.qc_before.gravity_total,
              r.evaluation.qc_after.gravity_total, s);
  if (mag) ErrorLine("|B| - B", "(nT)", r.evaluation.qc_before.field_total, r.evaluation.qc_after.field_total, s);
  if (mag && grav) ErrorLine("dip", "(deg)", r.evaluation.qc_before.dip, r.evaluation.qc_after.dip, s);
}

void ResidualsAndQc(const FitResult& r, std::string* s) {
  const bool mag = HasMagnetic(r), grav = HasGravity(r);
  const std::string gu = GravityUnit(r.config.reference);
  const bool invariant = r.config.objective.kind == ObjectiveKind::kInvariant;
  *s += invariant ? "\nresidual rms of the magnitudes:" : "\nresidual rms per component:";
  if (grav) Appendf(s, " gravity %.4g %s", r.evaluation.residual_rms_gravity, gu.c_str());
  if (mag) Appendf(s, "%s magnetic %.4g nT", grav ? "," : "", r.evaluation.residual_rms_magnetic);
  *s += "\nfield QC after:";
  if (grav) Appendf(s, " |G|-G max %.3g %s", r.evaluation.qc_after.gravity_total.max_abs, gu.c_str());
  if (mag) Appendf(s, "%s |B|-B max %.3g nT", grav ? "," : "", r.evaluation.qc_after.field_total.max_abs);
  if (mag && grav) Appendf(s, ", dip max %.3g deg", r.evaluation.qc_after.dip.max_abs);
  *s += "\n";
}

void Findings(const FitResult& r, std::string* s) {
  for (const auto& g : r.prepared.gauge) *s += "gauge (not seen by the invariants): " + g + "\n";
  if (!r.prepared.unused.empty())
    *s += std::string("fitted: the ") + (HasGravity(r) ? "gravity" : "magnetic") +
          (r.rate_series ? " and rate triads" : " triad only") + " (" + std::to_string(r.prepared.unused.size()) +
          " coefficients of the other triad and of the alignment not fitted)\n";
  if (r.static_detection) {
    const StaticDetection& d = *r.static_detection;
    Appendf(s, "static intervals: %zu of a %zu-row series (window %zu samples, threshold %.4g%s)\n",
            d.intervals.size(), d.rows, d.window, d.threshold, d.automatic ? ", automatic" : "");
  }
  if (r.rate_series) *s += RateSeriesSummaryLine(*r.rate_series);
  if (!r.evaluation.largest_residuals.empty()) {
    *s += "largest normalised residuals (noise sigmas; the top one is ~4 on clean data, mis-set stations stand far "
          "above):";
    for (size_t i = 0; i < r.evaluation.largest_residuals.size() && i < 3; ++i)
      Appendf(s, " %s %s %.1f", r.evaluation.largest_residuals[i].station.c_str(),
              ToString(r.evaluation.largest_residuals[i].triad), r.evaluation.largest_residuals[i].normalised);
    *s += "\n";
  }
  if (!r.evaluation.down_weighted.empty()) {
    Appendf(s, "down-weighted by the robust loss, beyond %g noise sigmas (%zu):", r.config.max_normalised_residual,
            r.evaluation.down_weighted.size());
    for (size_t i = 0; i < r.evaluation.down_weighted.size() && i < 5; ++i)
      Appendf(s, " %s %s %.0f", r.evaluation.down_weighted[i].station.c_str(),
              ToString(r.evaluation.down_weighted[i].triad), r.evaluation.down_weighted[i].normalised);
    *s += r.evaluation.down_weighted.size() > 5 ? " ...\n" : "\n";
  }
}

void IdentifiabilityLines(const FitResult& r, std::string* s) {
  Appendf(s, "identifiability: rank %zu of %zu, condition %.3g\n", r.assessment.identifiability.rank,
          r.assessment.free_names.size(), r.assessment.identifiability.condition);
  for (const auto& d : r.assessment.identifiability.directions) *s += "  weak direction: " + d + "\n";
  for (const auto& w : r.assessment.weak_by_sigma)
    *s += "  weak coefficient: " + r.coefficients[w.index].name + ": " + w.reason + "\n";
  if (!r.assessment.fixed_weak.empty()) {
    *s += "fixed at nominal (allow_weak), not determined by the data:";
    for (const auto& n : r.assessment.fixed_weak) *s += " " + n;
    *s += "\n";
  }
}

}  // namespace

std::string SummaryText(const FitResult& r) {
  std::string s;
  Header(r, &s);
  ErrorTable(r, &s);
  ResidualsAndQc(r, &s);
  Findings(r, &s);
  IdentifiabilityLines(r, &s);
  return s;
}

}  // namespace incal
