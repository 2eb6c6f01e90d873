#include "history/drift.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <map>

namespace incal {

namespace {

// Seconds since the epoch of an ISO date or time ("2026-12-21" or
// "2026-12-21T17:40:00Z"); nullopt when it is neither.
std::optional<std::time_t> Parse(const std::string& iso) {
  std::tm tm{};
  int y, mo, d, h = 0, mi = 0, s = 0;
  if (std::sscanf(iso.c_str(), "%d-%d-%dT%d:%d:%d", &y, &mo, &d, &h, &mi, &s) < 3) return std::nullopt;
  tm.tm_year = y - 1900;
  tm.tm_mon = mo - 1;
  tm.tm_mday = d;
  tm.tm_hour = h;
  tm.tm_min = mi;
  tm.tm_sec = s;
  return timegm(&tm);
}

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

// Coefficient `name` of c; `hint` is where it usually is (the same model
// lists its coefficients in the same order every time).
const RecordedCoefficient* Find(const CalibrationRecord& c, const std::string& name, size_t hint = 0) {
  if (hint < c.coefficients.size() && c.coefficients[hint].name == name) return &c.coefficients[hint];
  for (const auto& k : c.coefficients)
    if (k.name == name) return &k;
  return nullptr;
}

std::vector<CoefficientChange> Changes(const CalibrationRecord& prev, const CalibrationRecord& cur,
                                       const DriftOptions& o) {
  std::vector<CoefficientChange> out;
  for (size_t i = 0; i < cur.coefficients.size(); ++i) {
    const RecordedCoefficient& k = cur.coefficients[i];
    const RecordedCoefficient* p = Find(prev, k.name, i);
    if (!p) continue;  // another model: nothing to compare
    CoefficientChange ch;
    ch.name = k.name;
    ch.unit = k.unit;
    ch.value = k.value;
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
    const RecordedCoefficient* a = Find(first, ch.name);
    const RecordedCoefficient* b = Find(last, ch.name);
    if (!a || !b) continue;
    bool same = true;
    for (size_t i = n - N + 1; i < n && same; ++i) {
      const RecordedCoefficient* x = Find(t->calibrations[i - 1], ch.name);
      const RecordedCoefficient* y = Find(t->calibrations[i], ch.name);
      same = x && y && (y->value - x->value) * (b->value - a->value) > 0;
    }
    const std::optional<double> s = Combined(a->sigma, b->sigma);
    const double total = b->value - a->value;
    ch.trend = same && s && std::abs(total) > o.k_sigma * *s && (std::isnan(ch.limit) || std::abs(total) > ch.limit);
  }
}

std::string Describe(const CoefficientChange& c, const DriftOptions& o) {
  char buf[300];
  std::snprintf(buf, sizeof buf, "%s: %s %+.4g %s since the previous calibration (%.1f sigma; limit %.3g %s)",
                c.name.c_str(), c.drift ? "drift" : "trend", c.change, c.unit.c_str(),
                c.sigma && *c.sigma > 0 ? std::abs(c.change) / *c.sigma : 0.0, c.limit, c.unit.c_str());
  std::string s = buf;
  if (c.trend) s += ", moving the same way over the last " + std::to_string(o.trend_calibrations) + " calibrations";
  return s;
}

}  // namespace

std::vector<ToolHistory> AnalyseDrift(std::vector<CalibrationRecord> records, const DriftOptions& o) {
  std::map<std::string, ToolHistory> tools;
  for (auto& r : records) tools[r.serial].calibrations.push_back(std::move(r));
  const std::optional<std::time_t> now = o.now.empty() ? std::optional<std::time_t>(std::time(nullptr)) : Parse(o.now);
  std::vector<ToolHistory> out;
  for (auto& [serial, t] : tools) {
    t.serial = serial;
    std::stable_sort(t.calibrations.begin(), t.calibrations.end(),
                     [](const CalibrationRecord& a, const CalibrationRecord& b) { return a.calibrated_at < b.calibrated_at; });
    t.changes.resize(t.calibrations.size());
    for (size_t i = 1; i < t.calibrations.size(); ++i) t.changes[i] = Changes(t.calibrations[i - 1], t.calibrations[i], o);
    MarkTrends(&t, o);
    for (const auto& c : t.changes.back())
      if (c.drift || c.trend) t.flags.push_back(Describe(c, o));
    const std::optional<std::time_t> last = Parse(t.calibrations.back().calibrated_at);
    t.overdue = o.overdue_days > 0 && now && last && std::difftime(*now, *last) > o.overdue_days * 86400.0;
    out.push_back(std::move(t));
  }
  return out;
}

}  // namespace incal
