// A test-only model with a single triad (accelerometer): per-axis scale and
// bias and triangular non-orthogonality, 9 coefficients. It exercises the
// single-triad path (datasets with only gx, gy, gz) end to end.
#include <string>
#include <vector>

#include "incal/model_sdk.h"

class GravityOnly : public incal::sdk::ModelBase {
 public:
  explicit GravityOnly(const incal::sdk::Options&) {
    const char* axes = "xyz";
    for (int a = 0; a < 3; ++a)
      coefficients_.push_back({std::string("K_G") + axes[a], INCAL_GROUP_GRAVITY, INCAL_KIND_SCALE, a});
    for (int a = 0; a < 3; ++a)
      coefficients_.push_back({std::string("B_G") + axes[a], INCAL_GROUP_GRAVITY, INCAL_KIND_BIAS, a});
    for (const char* n : {"Qg1", "Qg2", "Qg3"}) coefficients_.push_back({n, INCAL_GROUP_GRAVITY, INCAL_KIND_ANGLE});
    for (size_t i = 0; i < 9; ++i) columns_.push_back(i);
  }
  uint32_t Triads() const { return INCAL_TRIAD_BIT(INCAL_TRIAD_GRAVITY); }
  const std::vector<incal::sdk::Coefficient>& Coefficients() const { return coefficients_; }
  const std::vector<size_t>& Columns(int) const { return columns_; }
  void Nominal(double scale_g, double, double* p) const {
    for (int i = 0; i < 9; ++i) p[i] = i < 3 ? scale_g : 0.0;
  }
  template <typename T>
  void Correct(int, const T* c, const double* raw, T* out) const {
    T u[3];
    for (int i = 0; i < 3; ++i) u[i] = c[i] * raw[i] + c[3 + i];
    out[0] = u[0];
    out[1] = c[8] * u[0] + u[1];
    out[2] = c[7] * u[0] + c[6] * u[1] + u[2];
  }

 private:
  std::vector<incal::sdk::Coefficient> coefficients_;
  std::vector<size_t> columns_;
};

static const char* const kOptions[] = {nullptr};
INCAL_MODEL_PLUGIN(GravityOnly, "test-gravity-only", "test only: accelerometer triad alone (9 coefficients)",
                   kOptions, "")
