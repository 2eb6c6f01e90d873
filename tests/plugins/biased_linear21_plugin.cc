// A test-only, deliberately biased linear21: its accelerometer x scale is
// applied 1% too large, so the fitted K_Gx is 1% below the truth. The
// benchmark's z statistics must show it (|z mean| >> 1).
#include <vector>

#include "../../plugins/models/common/coefficient_tables.h"
#include "../../plugins/models/common/triad_transforms.h"
#include "incal/model_sdk.h"

class BiasedLinear21 : public incal::sdk::ModelBase {
 public:
  explicit BiasedLinear21(const incal::sdk::Options&) : layout_(incal::models::Linear21Layout()) {}
  uint32_t Triads() const { return INCAL_TRIAD_BIT(INCAL_TRIAD_GRAVITY) | INCAL_TRIAD_BIT(INCAL_TRIAD_MAGNETIC); }
  const std::vector<incal::sdk::Coefficient>& Coefficients() const { return layout_.coefficients; }
  const std::vector<size_t>& Columns(int triad) const { return layout_.columns[triad]; }
  void Nominal(double scale_g, double scale_b, double* p) const {
    for (int i = 0; i < 21; ++i) p[i] = 0.0;
    for (int i = 0; i < 3; ++i) p[i] = scale_g, p[6 + i] = scale_b;
  }
  // cols: K(3) B(3) Q(3) [Qr(3)], as linear21.
  template <typename T>
  void Correct(int triad, const T* c, const double* raw, T* out) const {
    T u[3], v[3];
    for (int i = 0; i < 3; ++i) u[i] = c[i] * raw[i] + c[3 + i];
    if (triad == INCAL_TRIAD_GRAVITY) u[0] = 1.01 * c[0] * raw[0] + c[3];  // the deliberate bias
    incal::models::ApplyL(c[6], c[7], c[8], u, v);
    if (triad == INCAL_TRIAD_GRAVITY) {
      for (int i = 0; i < 3; ++i) out[i] = v[i];
      return;
    }
    incal::models::ApplySmallAngleRotation(c[9], c[10], c[11], v, out);
  }

 private:
  incal::models::CoefficientLayout layout_;
};

static const char* const kOptions[] = {nullptr};
INCAL_MODEL_PLUGIN(BiasedLinear21, "test-biased-linear21",
                   "test only: linear21 with its K_Gx applied 1% too large (21 coefficients)", kOptions, "")
