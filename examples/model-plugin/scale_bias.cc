// An out-of-tree incal model plugin: per-axis scale and bias only
// (12 coefficients), built against the installed SDK.
//
//   G = K_G .* r_g + B_G        F = K_B .* r_b + B_B
//   order: K_Gx K_Gy K_Gz B_Gx B_Gy B_Gz K_Bx K_By K_Bz B_Bx B_By B_Bz
#include <string>
#include <vector>

#include "incal/model_sdk.h"

class ScaleBias : public incal::sdk::ModelBase {
 public:
  explicit ScaleBias(const incal::sdk::Options&) {
    const char* axes = "xyz";
    for (int t = 0; t < 2; ++t) {
      const std::string tri = t == 0 ? "G" : "B";
      const incal_group g = t == 0 ? INCAL_GROUP_GRAVITY : INCAL_GROUP_MAGNETIC;
      // {name, group, kind, sensor axis (0, 1, 2 = x, y, z; -1 for none)}
      for (int a = 0; a < 3; ++a) coefficients_.push_back({"K_" + tri + axes[a], g, INCAL_KIND_SCALE, a});
      for (int a = 0; a < 3; ++a) coefficients_.push_back({"B_" + tri + axes[a], g, INCAL_KIND_BIAS, a});
      for (size_t i = 0; i < 6; ++i) columns_[t].push_back(6 * t + i);
    }
  }
  uint32_t Triads() const { return INCAL_TRIAD_BIT(INCAL_TRIAD_GRAVITY) | INCAL_TRIAD_BIT(INCAL_TRIAD_MAGNETIC); }
  const std::vector<incal::sdk::Coefficient>& Coefficients() const { return coefficients_; }
  const std::vector<size_t>& Columns(int triad) const { return columns_[triad]; }
  // All biases zero and scales equal: a uniform scale (the identity at 1).
  void Nominal(double scale_g, double scale_b, double* p) const {
    for (int i = 0; i < 12; ++i) p[i] = 0;
    for (int i = 0; i < 3; ++i) p[i] = scale_g, p[6 + i] = scale_b;
  }
  // cols: the triad's K (3) then B (3).
  template <typename T>
  void Correct(int /*triad*/, const T* c, const double* raw, T* out) const {
    for (int i = 0; i < 3; ++i) out[i] = c[i] * raw[i] + c[3 + i];
  }

 private:
  std::vector<incal::sdk::Coefficient> coefficients_;
  std::vector<size_t> columns_[2];
};

static const char* const kOptions[] = {nullptr};

INCAL_MODEL_PLUGIN(ScaleBias, "example-scale-bias", "per-axis scale and bias only (12 coefficients)", kOptions, "")
