#include "history/fleet_spread.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace incal {

namespace {

// Welford's running mean and variance: one pass, no copies of the values.
struct Running {
  size_t n = 0;
  double mean = 0, m2 = 0, min = 0, max = 0;
  void Add(double v) {
    if (n == 0) min = max = v;
    min = std::min(min, v);
    max = std::max(max, v);
    ++n;
    const double d = v - mean;
    mean += d / static_cast<double>(n);
    m2 += d * (v - mean);
  }
};

}  // namespace

std::vector<CoefficientSpread> FleetSpread(const std::vector<ToolHistory>& tools) {
  // (model, coefficient position in the model's first listing) -> month -> values.
  struct Entry {
    CoefficientSpread spread;
    std::map<std::string, Running> months;
  };
  std::map<std::string, std::vector<Entry>> by_model;
  std::map<std::pair<std::string, std::string>, size_t> where;  // (model, name) -> index in by_model[model]
  for (const ToolHistory& t : tools)
    for (const CalibrationRecord& c : t.calibrations) {
      const std::string month = c.calibrated_at.substr(0, 7);
      std::vector<Entry>& entries = by_model[c.model];
      for (size_t i = 0; i < c.coefficients.size(); ++i) {
        const RecordedCoefficient& k = c.coefficients[i];
        if (!std::isfinite(k.value)) continue;
        // The model's coefficients are in the same order in every calibration.
        size_t at = i;
        if (at >= entries.size() || entries[at].spread.name != k.name) {
          auto it = where.find({c.model, k.name});
          if (it == where.end()) {
            it = where.emplace(std::make_pair(c.model, k.name), entries.size()).first;
            Entry e;
            e.spread = {c.model, k.name, k.unit, {}};
            entries.push_back(std::move(e));
          }
          at = it->second;
        }
        entries[at].months[month].Add(k.value);
      }
    }
  std::vector<CoefficientSpread> out;
  for (auto& [model, entries] : by_model)
    for (Entry& e : entries) {
      for (const auto& [month, r] : e.months)
        e.spread.months.push_back(
            {month, r.n, r.mean, r.n > 1 ? std::sqrt(r.m2 / static_cast<double>(r.n - 1)) : 0.0, r.min, r.max});
      out.push_back(std::move(e.spread));
    }
  return out;
}

}  // namespace incal
