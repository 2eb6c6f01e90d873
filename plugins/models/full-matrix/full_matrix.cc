// full-matrix: a full 3x3 matrix and a bias per triad (24 coefficients).
//
//   G = M_G r_g + b_G        F = M_B r_b + b_B
//
// Coefficient order: M_G11 M_G12 M_G13 M_G21 ... M_G33 (row-major) b_Gx b_Gy b_Gz
//                    M_B11 ... M_B33 b_Bx b_By b_Bz
// Each matrix holds scale, non-orthogonality and the triad's absolute
// rotation, so do not combine it with separate K, L or R terms. The model
// is linear in its coefficients: with the reference objective the host's
// linear least-squares initial guess is already the optimum.
#include <string>
#include <vector>

#include "../common/coefficient_tables.h"
#include "../common/normal_form.h"
#include "incal/model_sdk.h"

namespace {

using incal::sdk::Coefficient;

class FullMatrix : public incal::sdk::ModelBase {
 public:
  static constexpr bool kHasAnalyticJacobian = true;
  static constexpr bool kLinearInParameters = true;
  static constexpr bool kHasNormalForm = true;

  explicit FullMatrix(const incal::sdk::Options& options) {
    jet_jacobian_ = options.GetChoice("jacobian", "analytic", {"analytic", "jet"}) == "jet";
    const incal::models::CoefficientLayout layout = incal::models::FullMatrixLayout();
    coefficients_ = layout.coefficients;
    gravity_columns_ = layout.columns[0];
    magnetic_columns_ = layout.columns[1];
  }

  uint32_t Triads() const {
    return INCAL_TRIAD_BIT(INCAL_TRIAD_GRAVITY) | INCAL_TRIAD_BIT(INCAL_TRIAD_MAGNETIC);
  }
  const std::vector<Coefficient>& Coefficients() const { return coefficients_; }
  const std::vector<size_t>& Columns(int triad) const {
    return triad == INCAL_TRIAD_GRAVITY ? gravity_columns_ : magnetic_columns_;
  }
  void Nominal(double scale_g, double scale_b, double* p) const {
    for (int i = 0; i < 24; ++i) p[i] = 0.0;
    for (int i = 0; i < 3; ++i) {
      p[4 * i] = scale_g;
      p[12 + 4 * i] = scale_b;
    }
  }

  // cols: M (9, row-major), b (3).
  template <typename T>
  void Correct(int /*triad*/, const T* c, const double* raw, T* out) const {
    for (int i = 0; i < 3; ++i) out[i] = c[3 * i] * raw[0] + c[3 * i + 1] * raw[1] + c[3 * i + 2] * raw[2] + c[9 + i];
  }

  void NormalForm(const double* p, incal_normal_form* out) const {
    incal::models::SetFullMatrix(1.0, p, &out->triad[INCAL_TRIAD_GRAVITY]);
    incal::models::SetFullMatrix(1.0, p + 12, &out->triad[INCAL_TRIAD_MAGNETIC]);
    out->alignment_form = INCAL_ALIGNMENT_NONE;
  }

  bool EvaluateAnalytic(const incal_model_eval& r) const {
    if (jet_jacobian_) return false;
    for (int t = 0; t < 2; ++t) {
      const double* raw = t == 0 ? r.raw_g : r.raw_b;
      double* out = t == 0 ? r.out_g : r.out_b;
      double* jac = t == 0 ? r.jac_g : r.jac_b;
      if (raw == nullptr) continue;
      for (size_t s = 0; s < r.n; ++s) {
        const double* c = r.params + s * r.params_stride + 12 * t;
        const double* x = raw + 3 * s;
        if (out)
          for (int i = 0; i < 3; ++i) out[3 * s + i] = c[3 * i] * x[0] + c[3 * i + 1] * x[1] + c[3 * i + 2] * x[2] + c[9 + i];
        if (!jac) continue;
        double* j = jac + 36 * s;  // 3 rows x 12 columns
        for (int i = 0; i < 3; ++i) {
          double* row = j + 12 * i;
          for (int k = 0; k < 12; ++k) row[k] = 0.0;
          for (int k = 0; k < 3; ++k) row[3 * i + k] = x[k];
          row[9 + i] = 1.0;
        }
      }
    }
    return true;
  }

 private:
  bool jet_jacobian_ = false;
  std::vector<Coefficient> coefficients_;
  std::vector<size_t> gravity_columns_, magnetic_columns_;
};

const char* const kOptionNames[] = {"jacobian", nullptr};

}  // namespace

INCAL_MODEL_PLUGIN(FullMatrix, "full-matrix",
                   "full 3x3 matrix and bias per triad: scale, non-orthogonality and absolute rotation "
                   "(24 coefficients, linear)",
                   kOptionNames, "jacobian: analytic | jet (default analytic; jet is for checking)")
