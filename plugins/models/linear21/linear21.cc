// linear21: the founding paper's 21-coefficient correction (see README.md).
//
//   u_g = K_G .* r_g + B_G,   G = L(Qg1, Qg2, Qg3) u_g
//   u_b = K_B .* r_b + B_B,   F = R(Qr4, Qr5, Qr6) L(Qb1, Qb2, Qb3) u_b
//   L(q1, q2, q3) = [[1, 0, 0], [q3, 1, 0], [q2, q1, 1]]
//   R = I + S (rotation: small-angle) or exp(S) (rotation: exact),
//   S = [[0, q4, -q5], [-q4, 0, q6], [q5, -q6, 0]]
//
// Coefficient order: K_Gx K_Gy K_Gz B_Gx B_Gy B_Gz K_Bx K_By K_Bz B_Bx B_By B_Bz
//                    Qg1 Qg2 Qg3 Qb1 Qb2 Qb3 Qr4 Qr5 Qr6   (angles in radians)
// With `rate: true` the rate triad follows in the magnetometer's structure:
//   u_w = K_W .* r_w + B_W,   W = R(Qw4, Qw5, Qw6) L(Qw1, Qw2, Qw3) u_w
//   K_Wx K_Wy K_Wz B_Wx B_Wy B_Wz Qw1 .. Qw6
// (a gyro has no gravity of its own, so all six angles are free: R L spans
// every small off-diagonal term).
// All-zero angles and biases with unit scales are the identity.
#include <cmath>
#include <string>
#include <vector>

#include "../common/coefficient_tables.h"
#include "../common/normal_form.h"
#include "../common/triad_transforms.h"
#include "incal/model_sdk.h"

namespace {

using incal::models::ApplyExactRotation;
using incal::models::ApplyL;
using incal::models::ApplySmallAngleRotation;
using incal::sdk::Coefficient;

class Linear21 : public incal::sdk::ModelBase {
 public:
  static constexpr bool kHasAnalyticJacobian = true;
  static constexpr bool kHasNormalForm = true;

  explicit Linear21(const incal::sdk::Options& options) {
    exact_rotation_ =
        options.GetChoice("rotation", "small-angle", {"small-angle", "exact"}) == "exact";
    jet_jacobian_ = options.GetChoice("jacobian", "analytic", {"analytic", "jet"}) == "jet";
    rate_ = options.GetBool("rate", false);
    incal::models::CoefficientLayout layout = incal::models::Linear21Layout();
    if (rate_) incal::models::AppendLinearRateTriad(&layout);
    coefficients_ = layout.coefficients;
    for (int t = 0; t < 3; ++t) columns_[t] = layout.columns[t];
  }

  uint32_t Triads() const {
    return INCAL_TRIAD_BIT(INCAL_TRIAD_GRAVITY) | INCAL_TRIAD_BIT(INCAL_TRIAD_MAGNETIC) |
           (rate_ ? INCAL_TRIAD_BIT(INCAL_TRIAD_RATE) : 0u);
  }
  const std::vector<Coefficient>& Coefficients() const { return coefficients_; }
  const std::vector<size_t>& Columns(int triad) const { return columns_[triad]; }
  // The rate triad's scale is not the host's to choose (Nominal has no
  // argument for it): 1, i.e. raw rates already in rad/s; a fit of raw
  // counts starts from the data (docs/gyroscopes.md).
  void Nominal(double scale_g, double scale_b, double* p) const {
    for (size_t i = 0; i < coefficients_.size(); ++i) p[i] = 0.0;
    for (int i = 0; i < 3; ++i) {
      p[i] = scale_g;
      p[6 + i] = scale_b;
      if (rate_) p[21 + i] = 1.0;
    }
  }

  // cols: K(3) B(3) Q(3) [Qr(3) for the magnetic triad].
  template <typename T>
  void Correct(int triad, const T* c, const double* raw, T* out) const {
    T u[3];
    for (int i = 0; i < 3; ++i) u[i] = c[i] * raw[i] + c[3 + i];
    T v[3];
    ApplyL(c[6], c[7], c[8], u, v);
    if (triad == INCAL_TRIAD_GRAVITY) {
      for (int i = 0; i < 3; ++i) out[i] = v[i];
      return;
    }
    if (exact_rotation_)
      ApplyExactRotation(c[9], c[10], c[11], v, out);
    else
      ApplySmallAngleRotation(c[9], c[10], c[11], v, out);
  }

  // u = K .* x + B, v = L u; F = R v (plugin_abi.h).
  void NormalForm(const double* p, incal_normal_form* out) const {
    incal::models::SetScaleBiasTriangular(p, p + 3, p + 12, &out->triad[INCAL_TRIAD_GRAVITY]);
    incal::models::SetScaleBiasTriangular(p + 6, p + 9, p + 15, &out->triad[INCAL_TRIAD_MAGNETIC]);
    out->alignment_form = exact_rotation_ ? INCAL_ALIGNMENT_EXACT : INCAL_ALIGNMENT_SMALL_ANGLE;
    for (int i = 0; i < 3; ++i) out->alignment[i] = p[18 + i];
  }

  bool EvaluateAnalytic(const incal_model_eval& r) const {
    if (exact_rotation_ || jet_jacobian_) return false;
    if (r.raw_g != nullptr) EvaluateGravity(r);
    if (r.raw_b != nullptr) EvaluateRotated(r.n, r.params, r.params_stride, r.raw_b, r.out_b, r.jac_b, 6, 9, 15, 18);
    if (rate_ && r.raw_w != nullptr)
      EvaluateRotated(r.n, r.params, r.params_stride, r.raw_w, r.out_w, r.jac_w, 21, 24, 27, 30);
    return true;
  }

 private:
  // Analytic Jacobian, gravity columns K(3) B(3) Qg1 Qg2 Qg3.
  void EvaluateGravity(const incal_model_eval& r) const {
    for (size_t s = 0; s < r.n; ++s) {
      const double* p = r.params + s * r.params_stride;
      const double* raw = r.raw_g + 3 * s;
      const double q1 = p[12], q2 = p[13], q3 = p[14];
      const double u0 = p[0] * raw[0] + p[3], u1 = p[1] * raw[1] + p[4],
                   u2 = p[2] * raw[2] + p[5];
      if (r.out_g) {
        double* g = r.out_g + 3 * s;
        g[0] = u0;
        g[1] = q3 * u0 + u1;
        g[2] = q2 * u0 + q1 * u1 + u2;
      }
      if (!r.jac_g) continue;
      double* j = r.jac_g + 27 * s;
      // columns of L: (1, q3, q2), (0, 1, q1), (0, 0, 1)
      const double L[3][3] = {{1, 0, 0}, {q3, 1, 0}, {q2, q1, 1}};
      for (int i = 0; i < 3; ++i) {
        double* row = j + 9 * i;
        for (int k = 0; k < 3; ++k) {
          row[k] = L[i][k] * raw[k];
          row[3 + k] = L[i][k];
        }
      }
      // d/dq1 = (0, 0, u1), d/dq2 = (0, 0, u0), d/dq3 = (0, u0, 0)
      j[6] = 0, j[7] = 0, j[8] = 0;
      j[15] = 0, j[16] = 0, j[17] = u0;
      j[24] = u1, j[25] = u0, j[26] = 0;
    }
  }

  // Analytic Jacobian of R L (K .* raw + B), columns K(3) B(3) L's q1 q2 q3
  // and R's q4 q5 q6, at parameter offsets k, b, l, rot: the magnetometer
  // (6, 9, 15, 18) and the rate triad (21, 24, 27, 30).
  void EvaluateRotated(size_t n, const double* params, size_t stride, const double* raw_all, double* out,
                       double* jac, int k, int b, int l, int rot) const {
    for (size_t s = 0; s < n; ++s) {
      const double* p = params + s * stride;
      const double* raw = raw_all + 3 * s;
      const double q1 = p[l], q2 = p[l + 1], q3 = p[l + 2], q4 = p[rot], q5 = p[rot + 1], q6 = p[rot + 2];
      const double u[3] = {p[k] * raw[0] + p[b], p[k + 1] * raw[1] + p[b + 1], p[k + 2] * raw[2] + p[b + 2]};
      const double v[3] = {u[0], q3 * u[0] + u[1], q2 * u[0] + q1 * u[1] + u[2]};
      const double R[3][3] = {{1, q4, -q5}, {-q4, 1, q6}, {q5, -q6, 1}};
      if (out) {
        double* f = out + 3 * s;
        for (int i = 0; i < 3; ++i) f[i] = R[i][0] * v[0] + R[i][1] * v[1] + R[i][2] * v[2];
      }
      if (!jac) continue;
      const double L[3][3] = {{1, 0, 0}, {q3, 1, 0}, {q2, q1, 1}};
      double* j = jac + 36 * s;
      for (int i = 0; i < 3; ++i) {
        double* row = j + 12 * i;
        for (int k = 0; k < 3; ++k) {
          const double m = R[i][0] * L[0][k] + R[i][1] * L[1][k] + R[i][2] * L[2][k];
          row[k] = m * raw[k];
          row[3 + k] = m;
        }
        row[6] = u[1] * R[i][2];                    // Qb1
        row[7] = u[0] * R[i][2];                    // Qb2
        row[8] = u[0] * R[i][1];                    // Qb3
        row[9] = i == 0 ? v[1] : i == 1 ? -v[0] : 0;  // Qr4
        row[10] = i == 0 ? -v[2] : i == 2 ? v[0] : 0;  // Qr5
        row[11] = i == 1 ? v[2] : i == 2 ? -v[1] : 0;  // Qr6
      }
    }
  }

  bool exact_rotation_ = false;
  bool jet_jacobian_ = false;
  bool rate_ = false;
  std::vector<Coefficient> coefficients_;
  std::vector<size_t> columns_[3];
};

const char* const kOptionNames[] = {"rotation", "jacobian", "rate", nullptr};

}  // namespace

INCAL_MODEL_PLUGIN(Linear21, "linear21",
                   "founding paper model: per-sensor scale and bias, triangular "
                   "non-orthogonality per triad, magnetometer-to-accelerometer misalignment "
                   "(21 coefficients)",
                   kOptionNames,
                   "rotation: small-angle | exact (default small-angle)\n"
                   "jacobian: analytic | jet (default analytic; jet is for checking)\n"
                   "rate: true | false (default false): also the rate triad wx wy wz, 12 coefficients")
