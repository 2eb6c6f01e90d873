#include "incal/station_results.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace incal {

StationResults EvaluateStations(const Model& model, const std::vector<double>& params, const Dataset& data,
                                const ReferenceField& ref, double min_inc_deg, const TemperatureTerms* temperature) {
  // In batches, so nothing per station is held beyond the results.
  constexpr size_t kBatch = 256;
  StationResults r;
  const size_t n = data.size();
  const bool ug = model.UsesTriad(INCAL_TRIAD_GRAVITY) && data.has_gravity;
  const bool ub = model.UsesTriad(INCAL_TRIAD_MAGNETIC) && data.has_magnetic;
  std::vector<double> og(3 * kBatch), ob(3 * kBatch), scratch;
  r.g.reserve(n);
  r.b.reserve(n);
  r.gravity = ug;
  r.magnetic = ub;
  r.declination_deg = ref.declination_deg;
  // Angles need the accelerometer: a magnetometer alone has no inclination.
  const bool angles = data.has_angles && ug;
  if (angles) r.errors.reserve(n);
  for (size_t first = 0; first < n; first += kBatch) {
    incal_model_eval req{};
    req.n = std::min(kBatch, n - first);
    req.raw_g = ug ? data.raw_g.data() + 3 * first : nullptr;
    req.raw_b = ub ? data.raw_b.data() + 3 * first : nullptr;
    req.out_g = ug ? og.data() : nullptr;
    req.out_b = ub ? ob.data() : nullptr;
    EvaluateBatch(model, params.data(), temperature, nullptr, first, req, &scratch);
    for (size_t i = 0; i < req.n; ++i) {
      const size_t s = first + i;
      r.g.push_back(ug ? Eigen::Vector3d(og[3 * i], og[3 * i + 1], og[3 * i + 2]) : Eigen::Vector3d::Zero());
      r.b.push_back(ub ? Eigen::Vector3d(ob[3 * i], ob[3 * i + 1], ob[3 * i + 2]) : Eigen::Vector3d::Zero());
      if (angles) r.errors.push_back(AngleErrors(r.Angles(s), data.angles[s], min_inc_deg));
    }
  }
  return r;
}

FieldQc ComputeQc(const StationResults& r, const ReferenceField& ref, bool magnetic) {
  StatsAccumulator g, b, dip;
  for (size_t s = 0; s < r.g.size(); ++s) {
    if (!r.gravity) {
      b.Add(r.b[s].norm() - ref.field_nT);
      continue;
    }
    if (!magnetic) {
      g.Add(r.g[s].norm() - ref.gravity);
      continue;
    }
    const FieldValues a = FieldOf(r.g[s], r.b[s]);
    g.Add(a.g_total - ref.gravity);
    b.Add(a.b_total - ref.field_nT);
    dip.Add(a.dip_deg ? std::optional<double>(*a.dip_deg - ref.dip_deg) : std::nullopt);
  }
  return {g.Result(), b.Result(), dip.Result()};
}

double ComponentRms(const StationResults& r, const Dataset& d, const ReferenceField& ref,
                    const std::vector<size_t>& stations, bool gravity, bool by_vector) {
  double ss = 0;
  if (!by_vector) {
    const double total = gravity ? ref.gravity : ref.field_nT;
    for (size_t s : stations) ss += std::pow((gravity ? r.g[s] : r.b[s]).norm() - total, 2);
    return stations.empty() ? 0 : std::sqrt(ss / stations.size());
  }
  for (size_t s : stations) {
    const Eigen::Vector3d t = gravity ? ForwardGravity(d.angles[s], ref) : ForwardMagnetic(d.angles[s], ref);
    ss += ((gravity ? r.g[s] : r.b[s]) - t).squaredNorm();
  }
  return stations.empty() ? 0 : std::sqrt(ss / (3.0 * stations.size()));
}

std::vector<float> NormalisedResiduals(const StationResults& res, const Dataset& d, const ReferenceField& ref,
                                       const std::vector<bool>& holdout, bool gravity, bool by_vector) {
  if (!(gravity ? d.has_gravity : res.magnetic)) return {};
  std::vector<float> norms(d.size());
  if (!by_vector) {
    const double total = gravity ? ref.gravity : ref.field_nT;
    std::vector<double> fitted;
    for (size_t s = 0; s < d.size(); ++s) {
      norms[s] = static_cast<float>(std::fabs((gravity ? res.g[s] : res.b[s]).norm() - total));
      if (!holdout[s]) fitted.push_back(norms[s]);
    }
    const double sigma = 1.4826 * Median(std::move(fitted));
    if (!(sigma > 0)) return {};
    for (float& v : norms) v = static_cast<float>(v / sigma);
    return norms;
  }
  if (!d.has_angles) return {};
  std::vector<double> comps;
  comps.reserve(3 * d.size());
  for (size_t s = 0; s < d.size(); ++s) {
    const Eigen::Vector3d e = gravity ? Eigen::Vector3d(res.g[s] - ForwardGravity(d.angles[s], ref))
                                      : Eigen::Vector3d(res.b[s] - ForwardMagnetic(d.angles[s], ref));
    norms[s] = static_cast<float>(e.norm());
    if (!holdout[s])
      for (int k = 0; k < 3; ++k) comps.push_back(std::fabs(e[k]));
  }
  const double sigma = 1.4826 * Median(std::move(comps));
  if (!(sigma > 0)) return {};
  for (float& v : norms) v = static_cast<float>(v / sigma);
  return norms;
}

std::vector<FlaggedResidual> LargestResiduals(const std::vector<float>& norm_g, const std::vector<float>& norm_b,
                                              const Dataset& d, const std::vector<bool>& holdout, size_t count) {
  // 8 bytes per station and triad; records are made only for the top few.
  struct Candidate {
    float normalised;
    uint32_t station_triad;  // station * 2 + triad
  };
  std::vector<Candidate> all;
  all.reserve(norm_g.size() + norm_b.size());
  for (size_t s = 0; s < norm_g.size(); ++s) all.push_back({norm_g[s], static_cast<uint32_t>(2 * s)});
  for (size_t s = 0; s < norm_b.size(); ++s) all.push_back({norm_b[s], static_cast<uint32_t>(2 * s + 1)});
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
