#include "jobs/coverage.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "base/number_text.h"

namespace incal {
namespace {

std::string Fmt(const char* format, double v) { return FormatPrintf(format, v); }

// Distance from x to the nearest of the sorted values; circular over 360 degrees when asked.
double Nearest(const std::vector<double>& sorted, double x, bool circular) {
  if (sorted.empty()) return 1e300;
  auto it = std::lower_bound(sorted.begin(), sorted.end(), x);
  double best = 1e300;
  if (it != sorted.end()) best = std::min(best, *it - x);
  if (it != sorted.begin()) best = std::min(best, x - *std::prev(it));
  if (circular) best = std::min({best, x + 360 - sorted.back(), sorted.front() + 360 - x});
  return best;
}

bool NearVertical(double inc_deg, double min_inc) { return inc_deg < min_inc || inc_deg > 180 - min_inc; }

struct AngleAxis {
  const char* kind;
  const char* label;
  double limit;
  bool circular;
  bool horizontal_only;  // undefined near vertical
  double (*get)(const StandAngles&);
};

const AngleAxis kAxes[] = {
    {"inclination", "inclination", 0, false, false, [](const StandAngles& a) { return a.inc_deg; }},
    {"toolface", "toolface", 0, true, true, [](const StandAngles& a) { return WrapDegrees360(a.tf_deg); }},
    {"azimuth", "azimuth", 0, true, true, [](const StandAngles& a) { return WrapDegrees360(a.azi_deg); }},
};

double LimitOf(const AngleAxis& axis, const CoverageLimits& l) {
  const std::string k = axis.kind;
  return k == "inclination" ? l.inclination_deg : k == "toolface" ? l.toolface_deg : l.azimuth_deg;
}

std::vector<double> FittedValues(const FitResult& r, const AngleAxis& axis) {
  std::vector<double> v;
  const Dataset& d = *r.data;
  for (size_t s = 0; s < d.size(); ++s) {
    if (r.prepared.is_holdout[s]) continue;
    if (axis.horizontal_only && NearVertical(d.angles[s].inc_deg, r.config.min_inclination_deg)) continue;
    v.push_back(axis.get(d.angles[s]));
  }
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

std::string Range(const std::vector<double>& v) {
  if (v.empty()) return "none";
  return Fmt("%g", v.front()) + " to " + Fmt("%g", v.back());
}

// Positions (held-out stations, or a schedule) against the fitted ones.
template <class Positions>
void CheckPositions(const FitResult& r, const CoverageLimits& limits, const Positions& positions,
                    const std::string& prefix, const std::string& what, std::vector<CoverageWarning>* out) {
  for (const AngleAxis& axis : kAxes) {
    const std::vector<double> fitted = FittedValues(r, axis);
    const double limit = LimitOf(axis, limits);
    double worst = 0;
    std::string where;
    size_t beyond = 0;
    for (const auto& p : positions) {
      const StandAngles& a = p.second;
      if (axis.horizontal_only && NearVertical(a.inc_deg, r.config.min_inclination_deg)) continue;
      const double dist = Nearest(fitted, axis.get(a), axis.circular);
      if (dist <= limit) continue;
      ++beyond;
      if (dist > worst) worst = dist, where = p.first + " at " + Fmt("%g", axis.get(a));
    }
    if (!beyond) continue;
    CoverageWarning w;
    w.kind = prefix + axis.kind;
    w.excess = worst - limit;
    w.text = axis.label + std::string(" coverage: ") + std::to_string(beyond) + " " + what + " more than " +
             Fmt("%g", limit) + " deg from every fitted " + axis.label + " (worst " +
             (worst > 1e299 ? std::string("no fitted value at all") : Fmt("%.3g", worst) + " deg, " + where) +
             "; the fit saw " + Range(fitted) + ")";
    out->push_back(w);
  }
}

bool HasNonlinearTerms(const FitResult& r) {
  for (const auto& c : r.coefficients)
    if (c.kind == CoefficientKind::kNonlinear && !c.fixed) return true;
  return false;
}

// Readings normalised by the triad's median norm over the fit stations: the
// range a polynomial's terms were determined on.
void CheckInputRange(const FitResult& r, const CoverageLimits& limits, std::vector<CoverageWarning>* out) {
  const Dataset& d = *r.data;
  for (int t = 0; t < 2; ++t) {
    const std::vector<double>& raw = t == 0 ? d.raw_g : d.raw_b;
    if (raw.empty()) continue;
    std::vector<double> norms;
    for (size_t s = 0; s < d.size(); ++s)
      if (!r.prepared.is_holdout[s])
        norms.push_back(
            std::sqrt(raw[3 * s] * raw[3 * s] + raw[3 * s + 1] * raw[3 * s + 1] + raw[3 * s + 2] * raw[3 * s + 2]));
    const double m = Median(norms);
    if (!(m > 0)) continue;
    for (int a = 0; a < 3; ++a) {
      double lo = 1e300, hi = -1e300;
      for (size_t s = 0; s < d.size(); ++s)
        if (!r.prepared.is_holdout[s]) lo = std::min(lo, raw[3 * s + a] / m), hi = std::max(hi, raw[3 * s + a] / m);
      double worst = 0, at = 0;
      std::string station;
      for (size_t s = 0; s < d.size(); ++s) {
        if (!r.prepared.is_holdout[s]) continue;
        const double u = raw[3 * s + a] / m;
        const double e = std::max(u - hi, lo - u);
        if (e > worst) worst = e, at = u, station = d.station[s];
      }
      if (!(worst > limits.input_margin)) continue;
      const std::string axis = std::string(t == 0 ? "g" : "b") + "xyz"[a];
      CoverageWarning w;
      w.kind = "input-range";
      w.excess = worst;
      w.text = "input range: validation readings reach " + axis + "/median = " + Fmt("%.3f", at) + " (" +
               station + ") where the fit saw " + Fmt("%.3f", lo) + " to " + Fmt("%.3f", hi) +
               "; the model's nonlinear terms extrapolate there";
      out->push_back(w);
    }
  }
}

}  // namespace

bool PassesFieldQc(const FitResult& r, size_t s, const CoverageLimits& l) {
  // The totals and dip that the station's angles carry, without the angles
  // (a batch asks this of every station of every dataset).
  const FieldValues a = FieldOf(r.evaluation.after.g[s], r.evaluation.after.b[s]);
  const ReferenceField& ref = r.config.reference;
  if (!r.data->raw_g.empty() && !(std::fabs(a.g_total - ref.gravity) <= l.qc_gravity * ref.gravity)) return false;
  if (r.evaluation.after.magnetic) {
    if (!(std::fabs(a.b_total - ref.field_nT) <= l.qc_field * ref.field_nT)) return false;
    if (a.dip_deg && !(std::fabs(*a.dip_deg - ref.dip_deg) <= l.qc_dip_deg)) return false;
  }
  return true;
}

std::vector<CoverageWarning> CoverageWarnings(const FitResult& r, const CoverageLimits& limits) {
  std::vector<CoverageWarning> out;
  if (!r.data || r.prepared.holdout_stations == 0 || r.evaluation.after.g.empty()) return out;
  const Dataset& d = *r.data;
  if (d.has_angles) {
    std::vector<std::pair<std::string, StandAngles>> held;
    for (size_t s = 0; s < d.size(); ++s)
      if (r.prepared.is_holdout[s]) held.emplace_back(d.station[s], d.angles[s]);
    CheckPositions(r, limits, held, "", "validation stations", &out);
  }
  if (HasNonlinearTerms(r)) CheckInputRange(r, limits, &out);
  size_t failed = 0;
  std::string first;
  for (size_t s = 0; s < d.size(); ++s)
    if (r.prepared.is_holdout[s] && !PassesFieldQc(r, s, limits)) {
      if (!failed) first = d.station[s];
      ++failed;
    }
  if (failed) {
    CoverageWarning w;
    w.kind = "field-qc";
    w.excess = static_cast<double>(failed) / static_cast<double>(r.prepared.holdout_stations);
    w.text = "field QC: " + std::to_string(failed) + " of " + std::to_string(r.prepared.holdout_stations) +
             " validation stations have a corrected field outside the QC limits (first: " + first + ")";
    out.push_back(w);
  }
  return out;
}

std::vector<CoverageWarning> ScheduleWarnings(const FitResult& r, const CoverageLimits& limits) {
  std::vector<CoverageWarning> out;
  if (limits.schedule.empty() || !r.data || !r.data->has_angles) return out;
  std::vector<std::pair<std::string, StandAngles>> positions;
  for (size_t i = 0; i < limits.schedule.size(); ++i)
    positions.emplace_back("schedule row " + std::to_string(i + 1), limits.schedule[i]);
  CheckPositions(r, limits, positions, "schedule-", "positions of " + limits.schedule_path, &out);
  return out;
}

}  // namespace incal
