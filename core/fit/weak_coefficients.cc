#include "fit/weak_coefficients.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "geometry/geometry.h"

namespace incal {

namespace {

// How coefficient i's sigma is judged: measure = sigma * factor against
// limit (factor 0: not judged), and the reason's format.
struct SigmaMeasure {
  double factor = 0, limit = 0;
  const char* format = nullptr;
};

class SigmaMeasures {
 public:
  SigmaMeasures(const CoefficientTable& t, const std::vector<double>& nominal, size_t P, const ReferenceField& ref,
                const WeakLimits& limits, double temperature_span)
      : t_(t), P_(P), ref_(ref), limits_(limits), span_(temperature_span) {
    // A triad's nominal scale: the largest |nominal| of its scale or matrix terms.
    for (size_t i = 0; i < P && i < t.names.size(); ++i)
      if ((t.kinds[i] == INCAL_KIND_SCALE || t.kinds[i] == INCAL_KIND_MATRIX) && t.groups[i] >= 0 && t.groups[i] < 3)
        triad_scale_[t.groups[i]] = std::max(triad_scale_[t.groups[i]], std::fabs(nominal[i]));
  }

  SigmaMeasure Of(size_t i) const {
    const double span = std::pow(span_, static_cast<int>(i / P_));
    const double total = t_.groups[i] == INCAL_GROUP_MAGNETIC ? ref_.field_nT : ref_.gravity;
    switch (t_.kinds[i]) {
      case INCAL_KIND_SCALE:
      case INCAL_KIND_MATRIX: {
        const double scale = t_.groups[i] >= 0 && t_.groups[i] < 3 ? triad_scale_[t_.groups[i]] : 0;
        if (!(scale > 0)) return {};
        return {span / scale, limits_.scale, "sigma%s is %.3g of the triad's nominal scale (limit %g)"};
      }
      case INCAL_KIND_BIAS:
      case INCAL_KIND_NONLINEAR:
        return {span / total, t_.kinds[i] == INCAL_KIND_BIAS ? limits_.bias : limits_.nonlinear,
                "sigma%s is %.3g of the reference total (limit %g)"};
      case INCAL_KIND_ANGLE:
        return {Rad2Deg(span), limits_.angle_deg, "sigma%s is %.3g deg (limit %g deg)"};
      default:
        return {};
    }
  }

 private:
  const CoefficientTable& t_;
  size_t P_;
  const ReferenceField& ref_;
  const WeakLimits& limits_;
  double span_;
  double triad_scale_[3] = {0, 0, 0};
};

}  // namespace

std::vector<WeakCoefficient> FindWeakCoefficients(const CoefficientTable& t, const ParameterMap& map,
                                                  const Eigen::VectorXd& sigma, const std::vector<double>& nominal,
                                                  size_t P, const ReferenceField& ref, const WeakLimits& limits,
                                                  double temperature_span) {
  const SigmaMeasures measures(t, nominal, P, ref, limits, temperature_span);
  std::vector<WeakCoefficient> out;
  char buf[200];
  for (size_t i = 0; i < t.names.size(); ++i) {
    const int f = map.free_index[i];
    if (f < 0) continue;
    const SigmaMeasure m = measures.Of(i);
    const double measure = sigma[f] * m.factor;
    if (!(m.factor > 0) || !(measure > m.limit)) continue;
    std::snprintf(buf, sizeof buf, m.format, i / P ? " over the data's temperature span" : "", measure, m.limit);
    out.push_back({i, measure / m.limit, buf});
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const WeakCoefficient& a, const WeakCoefficient& b) { return a.excess > b.excess; });
  return out;
}

std::vector<double> WeakSigmaLimits(const CoefficientTable& t, const ParameterMap& map,
                                    const std::vector<double>& nominal, size_t P, const ReferenceField& ref,
                                    const WeakLimits& limits, double temperature_span) {
  const SigmaMeasures measures(t, nominal, P, ref, limits, temperature_span);
  std::vector<double> out(map.num_free, std::numeric_limits<double>::infinity());
  for (size_t i = 0; i < t.names.size(); ++i) {
    const int f = map.free_index[i];
    const SigmaMeasure m = measures.Of(i);
    if (f >= 0 && m.factor > 0) out[f] = m.limit / m.factor;
  }
  return out;
}

}  // namespace incal
