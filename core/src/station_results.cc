#include "incal/station_results.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace incal {

StationResults EvaluateStations(const Model& model, const std::vector<double>& params, const Dataset& data,
                                double min_inc_deg, const TemperatureTerms* temperature) {
  // In batches, so nothing per station is held beyond the results.
  constexpr size_t kBatch = 256;
  StationResults r;
  const size_t n = data.size(), P = model.num_parameters();
  const bool ug = model.UsesTriad(INCAL_TRIAD_GRAVITY) && data.has_gravity;
  const bool ub = model.UsesTriad(INCAL_TRIAD_MAGNETIC) && data.has_magnetic;
  std::vector<double> og(3 * kBatch), ob(3 * kBatch), per_station(temperature ? kBatch * P : 0);
  r.g.reserve(n);
  r.b.reserve(n);
  r.magnetic = ub;
  if (data.has_angles) r.errors.reserve(n);
  for (size_t first = 0; first < n; first += kBatch) {
    const size_t m = std::min(kBatch, n - first);
    if (temperature)
      for (size_t i = 0; i < m; ++i) temperature->StationParams(params.data(), first + i, per_station.data() + i * P);
    incal_model_eval req{};
    req.n = m;
    req.params = temperature ? per_station.data() : params.data();
    req.params_stride = temperature ? P : 0;
    req.raw_g = ug ? data.raw_g.data() + 3 * first : nullptr;
    req.raw_b = ub ? data.raw_b.data() + 3 * first : nullptr;
    req.out_g = ug ? og.data() : nullptr;
    req.out_b = ub ? ob.data() : nullptr;
    model.Evaluate(req);
    for (size_t i = 0; i < m; ++i) {
      const size_t s = first + i;
      r.g.push_back(ug ? Eigen::Vector3d(og[3 * i], og[3 * i + 1], og[3 * i + 2]) : Eigen::Vector3d::Zero());
      r.b.push_back(ub ? Eigen::Vector3d(ob[3 * i], ob[3 * i + 1], ob[3 * i + 2]) : Eigen::Vector3d::Zero());
      if (data.has_angles) r.errors.push_back(AngleErrors(r.Angles(s), data.angles[s], min_inc_deg));
    }
  }
  return r;
}

FieldQc ComputeQc(const StationResults& r, const ReferenceField& ref, bool magnetic) {
  StatsAccumulator g, b, dip;
  for (size_t s = 0; s < r.g.size(); ++s) {
    const ComputedAngles a = r.Angles(s);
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
  // 8 bytes per station and triad (records are made only for the top few),
  // so a fit of many stations holds little beyond its per-station results.
  struct Candidate {
    float normalised;
    uint32_t station_triad;  // station * 2 + triad
  };
  std::vector<Candidate> all;
  all.reserve(d.size() * ((ug ? 1 : 0) + (ub ? 1 : 0)));
  for (int t = 0; t < 2; ++t) {
    if (!(t == 0 ? ug : ub)) continue;
    auto error = [&](size_t s) {
      return t == 0 ? Eigen::Vector3d(res.g[s] - ForwardGravity(d.angles[s], ref))
                    : Eigen::Vector3d(res.b[s] - ForwardMagnetic(d.angles[s], ref));
    };
    // One pass for the error norms and the fit stations' components.
    std::vector<float> norms(d.size());
    double sigma = 0;
    {
      std::vector<double> comps;
      comps.reserve(3 * d.size());
      for (size_t s = 0; s < d.size(); ++s) {
        const Eigen::Vector3d e = error(s);
        norms[s] = static_cast<float>(e.norm());
        if (!holdout[s])
          for (int k = 0; k < 3; ++k) comps.push_back(std::fabs(e[k]));
      }
      sigma = 1.4826 * Median(std::move(comps));
    }
    if (!(sigma > 0)) continue;
    for (size_t s = 0; s < d.size(); ++s)
      all.push_back({static_cast<float>(norms[s] / sigma), static_cast<uint32_t>(2 * s + t)});
  }
  const size_t k = std::min(count, all.size());
  std::partial_sort(all.begin(), all.begin() + k, all.end(),
                    [](const Candidate& a, const Candidate& b) { return a.normalised > b.normalised; });
  std::vector<FlaggedResidual> out;
  for (size_t i = 0; i < k; ++i) {
    const size_t s = all[i].station_triad / 2;
    out.push_back({d.station[s], all[i].station_triad % 2 == 0 ? "gravity" : "magnetic", all[i].normalised, holdout[s]});
  }
  return out;
}

}  // namespace incal
