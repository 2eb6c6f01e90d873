// Temperature terms for any model (docs/models.md): each coefficient becomes
//   p(T) = p0 + p1 (T - T0) [+ p2 (T - T0)^2]
// so the fitted vector is [p0 ; p1 ; p2] (model order within each block),
// named X, X@T1, X@T2. This is generic over the coefficient vector: models
// see per-station coefficients through the plugin ABI's parameter stride,
// and the core expands their Jacobians to [J, J dT, J dT^2].
#ifndef INCAL_TEMPERATURE_TERMS_H_
#define INCAL_TEMPERATURE_TERMS_H_

#include <algorithm>
#include <string>
#include <vector>

namespace incal {

struct TemperatureSpec {
  int order = 0;  // 0: none
  double reference_c = 25.0;
};

class TemperatureTerms {
 public:
  // temps: per-station temperatures of the dataset (must outlive this).
  TemperatureTerms(const TemperatureSpec& spec, const std::vector<double>& temps, size_t base_parameters)
      : order_(spec.order), t0_(spec.reference_c), temps_(&temps), P_(base_parameters) {}

  int order() const { return order_; }
  size_t base_parameters() const { return P_; }
  size_t expanded_parameters() const { return P_ * (order_ + 1); }
  double dT(size_t station) const { return (*temps_)[station] - t0_; }
  // The model's coefficients at one station's temperature.
  void StationParams(const double* coefficients, size_t station, double* out) const {
    const double d = dT(station);
    for (size_t i = 0; i < P_; ++i) {
      double v = coefficients[i], power = 1.0;
      for (int k = 1; k <= order_; ++k) {
        power *= d;
        v += coefficients[k * P_ + i] * power;
      }
      out[i] = v;
    }
  }
  static std::vector<std::string> Names(const std::vector<std::string>& base, int order) {
    std::vector<std::string> out = base;
    for (int k = 1; k <= order; ++k)
      for (const auto& n : base) out.push_back(n + "@T" + std::to_string(k));
    return out;
  }

 private:
  int order_;
  double t0_;
  const std::vector<double>* temps_;  // the dataset's column; the dataset outlives these terms
  size_t P_;
};

// The model's coefficients of n stations (idx[i], or first + i when idx is
// null), P per station, into out: each at its station's temperature, or p
// itself for every station when terms is null.
inline void StationCoefficients(const TemperatureTerms* terms, const double* p, size_t P, const size_t* idx,
                                size_t first, size_t n, double* out) {
  for (size_t i = 0; i < n; ++i) {
    const size_t s = idx ? idx[i] : first + i;
    if (terms)
      terms->StationParams(p, s, out + i * P);
    else
      std::copy(p, p + P, out + i * P);
  }
}

}  // namespace incal

#endif  // INCAL_TEMPERATURE_TERMS_H_
