#include "fit/station_results.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "base/parallel_for.h"

namespace incal {

namespace {

// Stations per unit of parallel work. Sums over stations are taken chunk by
// chunk and then over the chunks in order, on any number of threads, so
// they do not depend on the number.
constexpr size_t kChunk = 4096;

// fn(s, g, b) for every station in [begin, end) with its corrected vectors
// (zero without the triad), evaluated in batches so nothing per station is
// held here.
template <class Fn>
void ForEachCorrected(const Model& model, const std::vector<double>& params, const Dataset& data,
                      const TemperatureTerms* temperature, bool ug, bool ub, const Fn& fn, size_t begin = 0,
                      size_t end = static_cast<size_t>(-1)) {
  constexpr size_t kBatch = 256;
  const size_t n = std::min(end, data.size());
  std::vector<double> og(3 * kBatch), ob(3 * kBatch), scratch;
  for (size_t first = begin; first < n; first += kBatch) {
    const incal_model_eval req = EvalRequest(std::min(kBatch, n - first), ug ? data.raw_g.data() + 3 * first : nullptr,
                                             ub ? data.raw_b.data() + 3 * first : nullptr, og.data(), ob.data());
    EvaluateBatch(model, params.data(), temperature, nullptr, first, req, &scratch);
    for (size_t i = 0; i < req.n; ++i) {
      const Eigen::Vector3d g = ug ? Eigen::Vector3d(og[3 * i], og[3 * i + 1], og[3 * i + 2]) : Eigen::Vector3d::Zero();
      const Eigen::Vector3d b = ub ? Eigen::Vector3d(ob[3 * i], ob[3 * i + 1], ob[3 * i + 2]) : Eigen::Vector3d::Zero();
      fn(first + i, g, b);
    }
  }
}

}  // namespace

void QcAccumulator::Add(const Eigen::Vector3d& g, const Eigen::Vector3d& b) {
  if (!gravity_) {
    b_.Add(b.norm() - ref_.field_nT);
    return;
  }
  if (!magnetic_) {
    g_.Add(g.norm() - ref_.gravity);
    return;
  }
  const FieldValues a = FieldOf(g, b);
  g_.Add(a.g_total - ref_.gravity);
  b_.Add(a.b_total - ref_.field_nT);
  dip_.Add(a.dip_deg ? std::optional<double>(*a.dip_deg - ref_.dip_deg) : std::nullopt);
}

void QcAccumulator::Add(const ComputedAngles& a) {
  g_.Add(a.g_total - ref_.gravity);
  if (!magnetic_) return;
  b_.Add(a.b_total - ref_.field_nT);
  dip_.Add(a.dip_deg ? std::optional<double>(*a.dip_deg - ref_.dip_deg) : std::nullopt);
}

FieldQc QcAccumulator::Result() const { return {g_.Result(), b_.Result(), dip_.Result()}; }

StationResults EvaluateStations(const Model& model, const std::vector<double>& params, const Dataset& data,
                                const ReferenceField& ref, double min_inc_deg, const TemperatureTerms* temperature,
                                int threads) {
  StationResults r;
  const size_t n = data.size();
  const bool ug = model.UsesTriad(INCAL_TRIAD_GRAVITY) && data.has_gravity;
  const bool ub = model.UsesTriad(INCAL_TRIAD_MAGNETIC) && data.has_magnetic;
  r.g.resize(n);
  r.b.resize(n);
  r.gravity = ug;
  r.magnetic = ub;
  r.declination_deg = ref.declination_deg;
  // Angles need the accelerometer: a magnetometer alone has no inclination.
  const bool angles = data.has_angles && ug;
  if (angles) r.errors.resize(n);
  ParallelForChunks(threads, n, kChunk, [&](size_t, size_t first, size_t last) {
    ForEachCorrected(
        model, params, data, temperature, ug, ub,
        [&](size_t s, const Eigen::Vector3d& g, const Eigen::Vector3d& b) {
          r.g[s] = g;
          r.b[s] = b;
          if (angles) r.errors[s] = AngleErrors(r.Angles(s), data.angles[s], min_inc_deg);
        },
        first, last);
  });
  return r;
}

StationErrorsAndQc EvaluateErrorsAndQc(const Model& model, const std::vector<double>& params, const Dataset& data,
                                       const ReferenceField& ref, double min_inc_deg,
                                       const TemperatureTerms* temperature, bool magnetic_qc) {
  StationErrorsAndQc out;
  const bool ug = model.UsesTriad(INCAL_TRIAD_GRAVITY) && data.has_gravity;
  const bool ub = model.UsesTriad(INCAL_TRIAD_MAGNETIC) && data.has_magnetic;
  const bool angles = data.has_angles && ug;
  if (angles) out.errors.reserve(data.size());
  QcAccumulator qc(ref, ug, magnetic_qc);
  ForEachCorrected(model, params, data, temperature, ug, ub,
                   [&](size_t s, const Eigen::Vector3d& g, const Eigen::Vector3d& b) {
                     if (!angles) return qc.Add(g, b);
                     const ComputedAngles a = StationResults::CorrectedAngles(g, b, ub, ref.declination_deg);
                     // The angles' totals and dip are the QC's (computed once).
                     if (ub == magnetic_qc) qc.Add(a);
                     else qc.Add(g, b);
                     out.errors.push_back(AngleErrors(a, data.angles[s], min_inc_deg));
                   });
  out.qc = qc.Result();
  return out;
}

FieldQc ComputeQc(const StationResults& r, const ReferenceField& ref, bool magnetic) {
  QcAccumulator qc(ref, r.gravity, magnetic);
  for (size_t s = 0; s < r.g.size(); ++s) qc.Add(r.g[s], r.b[s]);
  return qc.Result();
}

namespace {

// Per chunk of stations: |residual components| of the fit stations, for
// the MAD (single precision is ample for a noise scale, and halves what a
// large fit holds), sums of squares and the first station half a field away.
struct ResidualPart {
  std::vector<float> comps_g, comps_b;
  double ss_g = 0, ss_b = 0;
  size_t fitted = 0;
  bool has_far = false;
  size_t far_station = 0;
  double far_fraction = 0;
  bool far_gravity = true;
};

// Station s's residual: its size into out's normalised_g/_b (scaled later),
// its components into the part when it is a fit station; returns
// |residual| / total for the far check.
double AddMagnitudeResidual(const Eigen::Vector3d& v, double total, bool fit, float* norm, std::vector<float>* comps,
                            double* ss) {
  const double e = std::fabs(v.norm() - total);
  *norm = static_cast<float>(e);
  if (fit) comps->push_back(static_cast<float>(e)), *ss += e * e;
  return e / total;
}

double AddVectorResidual(const Eigen::Vector3d& e, double total, bool fit, float* norm, std::vector<float>* comps,
                         double* ss) {
  *norm = static_cast<float>(e.norm());
  if (fit) {
    for (int k = 0; k < 3; ++k) comps->push_back(static_cast<float>(std::fabs(e[k])));
    *ss += e.squaredNorm();
  }
  return e.norm() / total;
}

void ChunkResiduals(const StationResults& r, const Dataset& d, const ReferenceField& ref,
                    const std::vector<bool>& holdout, const ResidualOptions& o, const DipTrig& dip, size_t first,
                    size_t last, ResidualPart* p, ReferenceResiduals* out) {
  const size_t per = o.by_vector ? 3 : 1;
  p->comps_g.reserve(o.gravity ? per * (last - first) : 0);
  p->comps_b.reserve(o.magnetic ? per * (last - first) : 0);
  for (size_t s = first; s < last; ++s) {
    const bool fit = !holdout[s];
    p->fitted += fit;
    double eg = 0, eb = 0;  // |residual| / total, for the far check
    if (!o.by_vector) {
      if (o.gravity) eg = AddMagnitudeResidual(r.g[s], ref.gravity, fit, &out->normalised_g[s], &p->comps_g, &p->ss_g);
      if (o.magnetic)
        eb = AddMagnitudeResidual(r.b[s], ref.field_nT, fit, &out->normalised_b[s], &p->comps_b, &p->ss_b);
    } else {
      const StandDirections t = Directions(d.angles[s], ref.declination_deg);
      if (o.gravity)
        eg = AddVectorResidual(r.g[s] - ref.gravity * t.down, ref.gravity, fit, &out->normalised_g[s], &p->comps_g,
                               &p->ss_g);
      if (o.magnetic)
        eb = AddVectorResidual(r.b[s] - ForwardField(t, dip, ref.field_nT), ref.field_nT, fit, &out->normalised_b[s],
                               &p->comps_b, &p->ss_b);
    }
    if (fit && !p->has_far && std::max(eg, eb) > 0.5) {
      p->has_far = true;
      p->far_station = s;
      p->far_fraction = std::max(eg, eb);
      p->far_gravity = eg >= eb;
    }
  }
}

// Sizes in noise sigmas: divided by 1.4826 MAD of the fit stations'
// components; none without noise.
void NormaliseByMad(std::vector<float>* norms, std::vector<float> comps) {
  const double sigma = 1.4826 * Median(std::move(comps));
  if (!(sigma > 0)) return norms->clear();
  for (float& v : *norms) v = static_cast<float>(v / sigma);
}

}  // namespace

ReferenceResiduals ResidualsAgainstReference(const StationResults& r, const Dataset& d, const ReferenceField& ref,
                                             const std::vector<bool>& holdout, ResidualOptions o) {
  ReferenceResiduals out;
  const size_t n = d.size();
  o.gravity = o.gravity && d.has_gravity && r.gravity;
  o.magnetic = o.magnetic && r.magnetic;
  if (o.by_vector && !d.has_angles) o.gravity = o.magnetic = false;
  if (o.gravity) out.normalised_g.resize(n);
  if (o.magnetic) out.normalised_b.resize(n);
  std::vector<ResidualPart> parts(ChunkCount(n, kChunk));
  const DipTrig dip(ref.dip_deg);
  ParallelForChunks(o.threads, n, kChunk, [&](size_t c, size_t first, size_t last) {
    ChunkResiduals(r, d, ref, holdout, o, dip, first, last, &parts[c], &out);
  });
  std::vector<float> comps_g, comps_b;
  double ss_g = 0, ss_b = 0;
  size_t fitted = 0, count_g = 0, count_b = 0;
  for (const ResidualPart& p : parts) count_g += p.comps_g.size(), count_b += p.comps_b.size();
  comps_g.reserve(count_g);
  comps_b.reserve(count_b);
  for (ResidualPart& p : parts) {
    comps_g.insert(comps_g.end(), p.comps_g.begin(), p.comps_g.end());
    comps_b.insert(comps_b.end(), p.comps_b.begin(), p.comps_b.end());
    std::vector<float>().swap(p.comps_g);
    std::vector<float>().swap(p.comps_b);
    ss_g += p.ss_g, ss_b += p.ss_b, fitted += p.fitted;
    if (p.has_far && !out.has_far) {
      out.has_far = true;
      out.far_station = p.far_station;
      out.far_fraction = p.far_fraction;
      out.far_gravity = p.far_gravity;
    }
  }
  const double per = o.by_vector ? 3.0 : 1.0;
  if (fitted) out.rms_g = std::sqrt(ss_g / (per * fitted)), out.rms_b = std::sqrt(ss_b / (per * fitted));
  ParallelFor(o.threads, 2, [&](size_t k, int) {  // the two medians at once
    if (k == 0 && o.gravity) NormaliseByMad(&out.normalised_g, std::move(comps_g));
    if (k == 1 && o.magnetic) NormaliseByMad(&out.normalised_b, std::move(comps_b));
  });
  return out;
}

std::vector<FlaggedResidual> LargestResiduals(const std::vector<float>& norm_g, const std::vector<float>& norm_b,
                                              const Dataset& d, const std::vector<bool>& holdout, size_t count,
                                              double above) {
  // 8 bytes per station and triad; records are made only for the top few.
  struct Candidate {
    float normalised;
    uint32_t station_triad;  // station * 2 + triad
  };
  std::vector<Candidate> all;
  all.reserve(norm_g.size() + norm_b.size());
  for (size_t s = 0; s < norm_g.size(); ++s)
    if (norm_g[s] > above) all.push_back({norm_g[s], static_cast<uint32_t>(2 * s)});
  for (size_t s = 0; s < norm_b.size(); ++s)
    if (norm_b[s] > above) all.push_back({norm_b[s], static_cast<uint32_t>(2 * s + 1)});
  const size_t k = std::min(count, all.size());
  std::partial_sort(all.begin(), all.begin() + k, all.end(),
                    [](const Candidate& a, const Candidate& b) { return a.normalised > b.normalised; });
  std::vector<FlaggedResidual> out;
  for (size_t i = 0; i < k; ++i) {
    const size_t s = all[i].station_triad / 2;
    out.push_back({d.station[s], all[i].station_triad % 2 == 0 ? Triad::kGravity : Triad::kMagnetic, all[i].normalised, holdout[s], s});
  }
  return out;
}

}  // namespace incal
