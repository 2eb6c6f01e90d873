#include "history/fleet_spread.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "geometry/statistics.h"

namespace incal {

namespace {

// The month's values: n, mean and std as every summary computes them, and
// the least and largest.
struct Running {
  StatsAccumulator stats;
  double min = INFINITY, max = -INFINITY;
  void Add(double v) {
    stats.Add(v);
    min = std::min(min, v);
    max = std::max(max, v);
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
      for (const auto& [month, r] : e.months) {
        const SummaryStats s = r.stats.Result();
        e.spread.months.push_back({month, s.n, s.mean, s.std, r.min, r.max});
      }
      out.push_back(std::move(e.spread));
    }
  return out;
}

}  // namespace incal
