#include "jobs/stand_route.h"

#include <algorithm>
#include <cmath>
#include <map>

namespace incal {
namespace {

constexpr double kPerDegree = 1e-6;
constexpr size_t kMaxStarts = 400;  // nearest-neighbour starts tried (all of them up to this many)

double AxisCost(double delta_deg, double cost) {
  const double d = std::fabs(delta_deg);
  return d > 1e-9 ? cost * (1.0 + kPerDegree * d) : 0.0;
}

// An open path through `ids` (indices into at) under ChangeCost.
std::vector<size_t> RouteGroup(const std::vector<StandAngles>& at, const std::vector<size_t>& ids,
                               const AxisCosts& costs) {
  const size_t n = ids.size();
  if (n < 3) return ids;
  std::vector<double> d(n * n);
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < n; ++j) d[i * n + j] = ChangeCost(at[ids[i]], at[ids[j]], costs);
  auto length = [&](const std::vector<size_t>& p) {
    double s = 0;
    for (size_t k = 1; k < p.size(); ++k) s += d[p[k - 1] * n + p[k]];
    return s;
  };
  std::vector<size_t> best;
  double best_length = 0;
  for (size_t start = 0; start < std::min(n, kMaxStarts); ++start) {
    std::vector<size_t> path{start};
    std::vector<bool> seen(n, false);
    seen[start] = true;
    while (path.size() < n) {
      size_t next = n;
      for (size_t j = 0; j < n; ++j)
        if (!seen[j] && (next == n || d[path.back() * n + j] < d[path.back() * n + next])) next = j;
      seen[next] = true;
      path.push_back(next);
    }
    const double l = length(path);
    if (best.empty() || l < best_length - 1e-12) best = path, best_length = l;
  }
  // 2-opt on the open path: reverse [i, j] when the two edges it changes
  // get cheaper (the costs are symmetric).
  for (bool improved = true; improved;) {
    improved = false;
    for (size_t i = 1; i + 1 < n; ++i)
      for (size_t j = i + 1; j < n; ++j) {
        const size_t a = best[i - 1], b = best[i], c = best[j];
        double before = d[a * n + b], after = d[a * n + c];
        if (j + 1 < n) before += d[c * n + best[j + 1]], after += d[b * n + best[j + 1]];
        if (after < before - 1e-12) {
          std::reverse(best.begin() + static_cast<long>(i), best.begin() + static_cast<long>(j) + 1);
          improved = true;
        }
      }
  }
  std::vector<size_t> out;
  for (size_t k : best) out.push_back(ids[k]);
  return out;
}

}  // namespace

double ChangeCost(const StandAngles& a, const StandAngles& b, const AxisCosts& costs) {
  return AxisCost(a.inc_deg - b.inc_deg, costs.inclination) +
         AxisCost(WrapDegrees180(a.tf_deg - b.tf_deg), costs.toolface) +
         AxisCost(WrapDegrees180(a.azi_deg - b.azi_deg), costs.azimuth);
}

std::vector<size_t> RoutePositions(const std::vector<StandAngles>& at, const std::vector<double>& temp_c,
                                   const AxisCosts& costs) {
  std::map<double, std::vector<size_t>> by_temperature;
  for (size_t i = 0; i < at.size(); ++i) by_temperature[temp_c.empty() ? 0.0 : temp_c[i]].push_back(i);
  std::vector<size_t> order;
  for (const auto& [t, ids] : by_temperature) {
    const std::vector<size_t> part = RouteGroup(at, ids, costs);
    order.insert(order.end(), part.begin(), part.end());
  }
  return order;
}

double PathCost(const std::vector<StandAngles>& at, const std::vector<size_t>& order, const AxisCosts& costs) {
  double s = 0;
  for (size_t k = 1; k < order.size(); ++k) s += ChangeCost(at[order[k - 1]], at[order[k]], costs);
  return s;
}

}  // namespace incal
