#include "fit/weak_coefficients.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "geometry/geometry.h"

namespace incal {

std::vector<WeakCoefficient> FindWeakCoefficients(const CoefficientTable& t, const ParameterMap& map,
                                                  const Eigen::VectorXd& sigma, const std::vector<double>& nominal,
                                                  size_t P, const ReferenceField& ref, const WeakLimits& limits,
                                                  double temperature_span) {
  // A triad's nominal scale: the largest |nominal| of its scale or matrix terms.
  double triad_scale[3] = {0, 0, 0};
  for (size_t i = 0; i < P && i < t.names.size(); ++i)
    if ((t.kinds[i] == INCAL_KIND_SCALE || t.kinds[i] == INCAL_KIND_MATRIX) && t.groups[i] >= 0 && t.groups[i] < 3)
      triad_scale[t.groups[i]] = std::max(triad_scale[t.groups[i]], std::fabs(nominal[i]));
  std::vector<WeakCoefficient> out;
  char buf[200];
  for (size_t i = 0; i < t.names.size(); ++i) {
    const int f = map.free_index[i];
    if (f < 0) continue;
    const int power = static_cast<int>(i / P);
    const double s = sigma[f] * std::pow(temperature_span, power);
    const std::string over = power ? " over the data's temperature span" : "";
    const double total = t.groups[i] == INCAL_GROUP_MAGNETIC ? ref.field_nT : ref.gravity;
    double measure = 0, limit = 0;
    const char* format = nullptr;  // the reason, made only for a weak one
    switch (t.kinds[i]) {
      case INCAL_KIND_SCALE:
      case INCAL_KIND_MATRIX: {
        const double scale = t.groups[i] >= 0 && t.groups[i] < 3 ? triad_scale[t.groups[i]] : 0;
        if (!(scale > 0)) continue;
        measure = s / scale, limit = limits.scale;
        format = "sigma%s is %.3g of the triad's nominal scale (limit %g)";
        break;
      }
      case INCAL_KIND_BIAS:
      case INCAL_KIND_NONLINEAR:
        measure = s / total, limit = t.kinds[i] == INCAL_KIND_BIAS ? limits.bias : limits.nonlinear;
        format = "sigma%s is %.3g of the reference total (limit %g)";
        break;
      case INCAL_KIND_ANGLE:
        measure = Rad2Deg(s), limit = limits.angle_deg;
        format = "sigma%s is %.3g deg (limit %g deg)";
        break;
      default: continue;
    }
    if (!(measure > limit)) continue;
    std::snprintf(buf, sizeof buf, format, over.c_str(), measure, limit);
    out.push_back({i, measure / limit, buf});
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const WeakCoefficient& a, const WeakCoefficient& b) { return a.excess > b.excess; });
  return out;
}

}  // namespace incal
