#include "incal/station_results.h"

#include <algorithm>
#include <cmath>

namespace incal {

StationResults EvaluateStations(const Model& model, const std::vector<double>& params, const Dataset& data,
                                double min_inc_deg, const TemperatureTerms* temperature) {
  StationResults r;
  const size_t n = data.size();
  std::vector<double> per_station;
  if (temperature) {
    per_station.resize(n * model.num_parameters());
    for (size_t s = 0; s < n; ++s)
      temperature->StationParams(params.data(), s, per_station.data() + s * model.num_parameters());
  }
  const bool ug = model.UsesTriad(INCAL_TRIAD_GRAVITY) && data.has_gravity;
  const bool ub = model.UsesTriad(INCAL_TRIAD_MAGNETIC) && data.has_magnetic;
  std::vector<double> og(ug ? 3 * n : 0), ob(ub ? 3 * n : 0);
  incal_model_eval req{};
  req.n = n;
  req.params = temperature ? per_station.data() : params.data();
  req.params_stride = temperature ? model.num_parameters() : 0;
  req.raw_g = ug ? data.raw_g.data() : nullptr;
  req.raw_b = ub ? data.raw_b.data() : nullptr;
  req.out_g = ug ? og.data() : nullptr;
  req.out_b = ub ? ob.data() : nullptr;
  model.Evaluate(req);
  r.g.reserve(n);
  r.b.reserve(n);
  r.angles.reserve(n);
  if (data.has_angles) r.errors.reserve(n);
  for (size_t s = 0; s < n; ++s) {
    r.g.push_back(ug ? Eigen::Vector3d(og[3 * s], og[3 * s + 1], og[3 * s + 2]) : Eigen::Vector3d::Zero());
    r.b.push_back(ub ? Eigen::Vector3d(ob[3 * s], ob[3 * s + 1], ob[3 * s + 2]) : Eigen::Vector3d::Zero());
    r.angles.push_back(ub ? InverseAngles(r.g[s], r.b[s]) : InverseAngles(r.g[s]));
    if (data.has_angles) r.errors.push_back(AngleErrors(r.angles[s], data.angles[s], min_inc_deg));
  }
  return r;
}

FieldQc ComputeQc(const StationResults& r, const ReferenceField& ref, bool magnetic) {
  StatsAccumulator g, b, dip;
  for (const ComputedAngles& a : r.angles) {
    g.Add(a.g_total - ref.gravity);
    if (!magnetic) continue;
    b.Add(a.b_total - ref.field_nT);
    dip.Add(a.dip_deg ? std::optional<double>(*a.dip_deg - ref.dip_deg) : std::nullopt);
  }
  return {g.Result(), b.Result(), dip.Result()};
}

double ComponentRms(const StationResults& r, const Dataset& d, const ReferenceField& ref,
                    const std::vector<size_t>& stations, bool gravity) {
  double ss = 0;
  for (size_t s : stations) {
    const Eigen::Vector3d t = gravity ? ForwardGravity(d.angles[s], ref) : ForwardMagnetic(d.angles[s], ref);
    ss += ((gravity ? r.g[s] : r.b[s]) - t).squaredNorm();
  }
  return stations.empty() ? 0 : std::sqrt(ss / (3.0 * stations.size()));
}

std::vector<FlaggedResidual> LargestResiduals(const StationResults& res, const Dataset& d, const ReferenceField& ref,
                                              const std::vector<bool>& holdout, bool ug, bool ub, size_t count) {
  std::vector<FlaggedResidual> all;
  for (int t = 0; t < 2; ++t) {
    if (!(t == 0 ? ug : ub)) continue;
    std::vector<Eigen::Vector3d> e(d.size());
    std::vector<double> comps;
    for (size_t s = 0; s < d.size(); ++s) {
      e[s] = t == 0 ? res.g[s] - ForwardGravity(d.angles[s], ref) : res.b[s] - ForwardMagnetic(d.angles[s], ref);
      if (!holdout[s])
        for (int k = 0; k < 3; ++k) comps.push_back(std::fabs(e[s][k]));
    }
    const double sigma = 1.4826 * Median(comps);
    if (!(sigma > 0)) continue;
    for (size_t s = 0; s < d.size(); ++s)
      all.push_back({d.station[s], t == 0 ? "gravity" : "magnetic", e[s].norm() / sigma, holdout[s]});
  }
  std::sort(all.begin(), all.end(),
            [](const FlaggedResidual& a, const FlaggedResidual& b) { return a.normalised > b.normalised; });
  if (all.size() > count) all.resize(count);
  return all;
}

}  // namespace incal
