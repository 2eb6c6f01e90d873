#include "certificate/propagation.h"

#include <algorithm>
#include <cmath>

namespace incal {
namespace {

constexpr double kStepInc[] = {0, 15, 30, 45, 60, 75, 90};
constexpr double kStepAzi[] = {0, 45, 90, 135, 180, 225, 270, 315};

// A step small against the term's effect and large against rounding.
double StepOf(const SensorTerm& t) {
  switch (t.kind) {
    case TermKind::kBias: return t.triad == Triad::kGravity ? 1e-5 : 1e-3;
    case TermKind::kScale: return 1e-7;
    case TermKind::kMisalignment: return 1e-5;
  }
  return 1e-6;
}

ComputedAngles Perturbed(const SensorTerm& term, double e, const StandAngles& at, const ReferenceField& field,
                         double conv) {
  Eigen::Vector3d g = ForwardGravity(at, field), b = ForwardMagnetic(at, field);
  PerturbReading(term, e, conv, &g, &b);
  return InverseAngles(g, b);
}

}  // namespace

TermWeights WeightsOf(const SensorTerm& term, const StandAngles& at, const ReferenceField& field, double conv) {
  const double h = StepOf(term);
  const bool vertical = std::sin(Deg2Rad(at.inc_deg)) < 1e-6;
  const ComputedAngles plus = Perturbed(term, h, at, field, conv);
  const ComputedAngles minus = Perturbed(term, vertical ? 0.0 : -h, at, field, conv);
  const double span = vertical ? h : 2 * h;
  TermWeights w;
  w.inc = Deg2Rad(plus.inc_deg - minus.inc_deg) / span;
  if (plus.azi_deg && minus.azi_deg && !vertical) w.azi = Deg2Rad(WrapDegrees180(*plus.azi_deg - *minus.azi_deg)) / span;
  w.g_total = (plus.g_total - minus.g_total) / conv / span;
  w.b_total = (plus.b_total - minus.b_total) / span;
  if (plus.dip_deg && minus.dip_deg) w.dip = Deg2Rad(*plus.dip_deg - *minus.dip_deg) / span;
  return w;
}

std::vector<AttitudeUncertainty> SurveyUncertainty(const TermMagnitudes& terms, const ReferenceField& field,
                                                   double conv) {
  std::vector<AttitudeUncertainty> out;
  for (double inc : kStepInc)
    for (double azi : kStepAzi) {
      double si = 0, sa = 0;
      int n = 0;
      bool azimuth = true;
      for (double tf = 0; tf < 360; tf += 30, ++n)
        for (const auto& [term, m] : terms) {
          const TermWeights w = WeightsOf(*term, {inc, tf, azi}, field, conv);
          si += w.inc * w.inc * m * m;
          if (w.azi) sa += *w.azi * *w.azi * m * m;
          else azimuth = false;
        }
      AttitudeUncertainty u;
      u.inc_deg = inc, u.azi_deg = azi;
      u.inc_sigma_deg = Rad2Deg(std::sqrt(si / n));
      if (azimuth) u.azi_sigma_deg = Rad2Deg(std::sqrt(sa / n));
      out.push_back(u);
    }
  return out;
}

FieldSigmas FieldQcSigmas(const TermMagnitudes& terms, const StandAngles& at, const ReferenceField& field,
                          double conv) {
  double sg = 0, sb = 0, sd = 0;
  for (const auto& [term, m] : terms) {
    const TermWeights w = WeightsOf(*term, at, field, conv);
    sg += w.g_total * w.g_total * m * m;
    sb += w.b_total * w.b_total * m * m;
    sd += w.dip * w.dip * m * m;
  }
  return {std::sqrt(sg), std::sqrt(sb), Rad2Deg(std::sqrt(sd))};
}

std::vector<QcBand> FieldQcBands(const TermMagnitudes& terms, const ReferenceField& field, double conv, double k) {
  std::vector<QcBand> out;
  for (double inc : kStepInc)
    for (double azi : kStepAzi) {
      QcBand band;
      band.inc_deg = inc, band.azi_deg = azi;
      bool first = true;
      for (double tf = 0; tf < 360; tf += 30) {
        const FieldSigmas s = FieldQcSigmas(terms, {inc, tf, azi}, field, conv);
        const FieldSigmas ks{k * s.g_total, k * s.b_total, k * s.dip_deg};
        if (first) band.low = band.high = ks, first = false;
        band.low = {std::min(band.low.g_total, ks.g_total), std::min(band.low.b_total, ks.b_total),
                    std::min(band.low.dip_deg, ks.dip_deg)};
        band.high = {std::max(band.high.g_total, ks.g_total), std::max(band.high.b_total, ks.b_total),
                     std::max(band.high.dip_deg, ks.dip_deg)};
      }
      out.push_back(band);
    }
  return out;
}

}  // namespace incal
