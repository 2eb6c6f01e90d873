#include "history/drift.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>

namespace incal {

namespace {

// The physical limit of a change of coefficient i of calibration c.
double Limit(const CalibrationRecord& c, size_t i, const DriftOptions& o) {
  const RecordedCoefficient& k = c.coefficients[i];
  if (k.name.find('@') != std::string::npos) return NAN;  // temperature terms: sigma only
  if (k.kind == "scale") return o.scale_relative * std::abs(k.value);
  if (k.kind == "matrix") {
    double size = 0;
    for (const auto& m : c.coefficients)
      if (m.kind == "matrix" && m.name.compare(0, 3, k.name, 0, 3) == 0) size = std::max(size, std::abs(m.value));
    return o.scale_relative * size;
  }
  if (k.kind == "angle") return o.angle_deg * 3.14159265358979323846 / 180.0;
  if (k.kind == "bias" || k.kind == "nonlinear") {
    const bool field = k.unit.find("nT") != std::string::npos;
    const std::optional<double> total = field ? c.reference_field_nT : c.reference_gravity;
    return total ? o.bias_relative * *total : NAN;
  }
  return NAN;
}

std::optional<double> Combined(const std::optional<double>& a, const std::optional<double>& b) {
  if (!a || !b) return std::nullopt;
  return std::hypot(*a, *b);
}

std::vector<CoefficientChange> Changes(const CalibrationRecord& prev, const CalibrationRecord& cur,
                                       const DriftOptions& o) {
  std::vector<CoefficientChange> out;
  out.reserve(cur.coefficients.size());
  for (size_t i = 0; i < cur.coefficients.size(); ++i) {
    const RecordedCoefficient& k = cur.coefficients[i];
    const RecordedCoefficient* p = FindCoefficient(prev, k.name, i);
    if (!p) continue;  // another model: nothing to compare
    CoefficientChange ch;
    ch.coefficient = i;
    ch.change = k.value - p->value;
    ch.sigma = Combined(k.sigma, p->sigma);
    ch.limit = Limit(cur, i, o);
    ch.drift = ch.sigma && std::abs(ch.change) > o.k_sigma * *ch.sigma &&
               (std::isnan(ch.limit) || std::abs(ch.change) > ch.limit);
    out.push_back(ch);
  }
  return out;
}

// Same sign over the last N calibrations, and beyond k sigmas and the limit in all.
void MarkTrends(ToolHistory* t, const DriftOptions& o) {
  const size_t n = t->calibrations.size(), N = static_cast<size_t>(std::max(2, o.trend_calibrations));
  if (n < N) return;
  const CalibrationRecord& first = t->calibrations[n - N];
  const CalibrationRecord& last = t->calibrations[n - 1];
  for (CoefficientChange& ch : t->changes[n - 1]) {
    const std::string& name = last.coefficients[ch.coefficient].name;
    const RecordedCoefficient* a = FindCoefficient(first, name, ch.coefficient);
    const RecordedCoefficient* b = &last.coefficients[ch.coefficient];
    if (!a) continue;
    bool same = true;
    for (size_t i = n - N + 1; i < n && same; ++i) {
      const RecordedCoefficient* x = FindCoefficient(t->calibrations[i - 1], name, ch.coefficient);
      const RecordedCoefficient* y = FindCoefficient(t->calibrations[i], name, ch.coefficient);
      same = x && y && (y->value - x->value) * (b->value - a->value) > 0;
    }
    const std::optional<double> s = Combined(a->sigma, b->sigma);
    const double total = b->value - a->value;
    ch.trend = same && s && std::abs(total) > o.k_sigma * *s && (std::isnan(ch.limit) || std::abs(total) > ch.limit);
  }
}

std::string Describe(const RecordedCoefficient& k, const CoefficientChange& c, const DriftOptions& o) {
  char buf[300];
  std::snprintf(buf, sizeof buf, "%s: %s %+.4g %s since the previous calibration (%.1f sigma; limit %.3g %s)",
                k.name.c_str(), c.drift ? "drift" : "trend", c.change, k.unit.c_str(),
                c.sigma && *c.sigma > 0 ? std::abs(c.change) / *c.sigma : 0.0, c.limit, k.unit.c_str());
  std::string s = buf;
  if (c.trend) s += ", moving the same way over the last " + std::to_string(o.trend_calibrations) + " calibrations";
  return s;
}

}  // namespace

std::vector<ToolHistory> AnalyseDrift(std::vector<CalibrationRecord> records, const DriftOptions& o) {
  auto before = [](const CalibrationRecord& a, const CalibrationRecord& b) {
    return a.serial != b.serial ? a.serial < b.serial : a.calibrated_at < b.calibrated_at;
  };
  if (!std::is_sorted(records.begin(), records.end(), before)) std::stable_sort(records.begin(), records.end(), before);
  const std::optional<std::time_t> now = o.now.empty() ? std::optional<std::time_t>(std::time(nullptr)) : ParseUtc(o.now);
  std::vector<ToolHistory> out;
  for (size_t begin = 0, end = 0; begin < records.size(); begin = end) {
    while (end < records.size() && records[end].serial == records[begin].serial) ++end;
    ToolHistory t;
    t.serial = records[begin].serial;
    t.calibrations.reserve(end - begin);
    for (size_t i = begin; i < end; ++i) t.calibrations.push_back(std::move(records[i]));
    t.changes.resize(t.calibrations.size());
    for (size_t i = 1; i < t.calibrations.size(); ++i) t.changes[i] = Changes(t.calibrations[i - 1], t.calibrations[i], o);
    MarkTrends(&t, o);
    const size_t last = t.calibrations.size() - 1;
    for (const auto& c : t.changes.back())
      if (c.drift || c.trend) t.flags.push_back(Describe(t.Of(last, c), c, o));
    const std::optional<std::time_t> at = ParseUtc(t.calibrations.back().calibrated_at);
    t.overdue = o.overdue_days > 0 && now && at && std::difftime(*now, *at) > o.overdue_days * 86400.0;
    out.push_back(std::move(t));
  }
  return out;
}

}  // namespace incal
