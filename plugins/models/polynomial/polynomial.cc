// polynomial: nonlinear sensor response (docs/models.md), options `order` (1..5)
// and `matrix` (triangular | full).
//
// Raw readings are normalised per triad, s = r / c, with c the median raw
// norm over the dataset (constants norm_g, norm_b, fixed before the fit and
// stored with the coefficients), so s is of order 1 and powers stay well
// conditioned. Per axis i:
//   triangular: u_i = B_i + K_i s_i + sum_{k=2..order} Ck_i s_i^k,
//               G = L(Qg) u_g, F = R(Qr) L(Qb) u_b          (as linear21)
//   full:       u_i = s_i + sum_{k=2..order} Ck_i s_i^k,
//               G = M_G u_g + b_G, F = M_B u_b + b_B        (as full-matrix)
// Coefficients: the base model's, in its order, then for k = 2..order
// Ck_Gx Ck_Gy Ck_Gz Ck_Bx Ck_By Ck_Bz. Counts 21 + 6(order-1) and
// 24 + 6(order-1); order 1 is linear21 / full-matrix with K and M scaled by c.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "../common/coefficient_tables.h"
#include "../common/normal_form.h"
#include "../common/triad_transforms.h"
#include "incal/model_sdk.h"

namespace {

using incal::sdk::Coefficient;

class Polynomial : public incal::sdk::ModelBase {
 public:
  static constexpr bool kHasAnalyticJacobian = true;
  static constexpr bool kHasNormalForm = true;

  explicit Polynomial(const incal::sdk::Options& options) {
    jet_jacobian_ = options.GetChoice("jacobian", "analytic", {"analytic", "jet"}) == "jet";
    order_ = static_cast<int>(options.GetInt("order", 3, 1, 5));
    full_ = options.GetChoice("matrix", "triangular", {"triangular", "full"}) == "full";
    exact_rotation_ = options.GetChoice("rotation", "small-angle", {"small-angle", "exact"}) == "exact";
    if (full_ && options.Has("rotation"))
      throw incal::sdk::OptionError("rotation: only meaningful with matrix: triangular (a full matrix holds the rotation)");
    const incal::models::CoefficientLayout layout =
        full_ ? incal::models::FullMatrixLayout() : incal::models::Linear21Layout();
    coefficients_ = layout.coefficients;
    columns_[0] = layout.columns[0];
    columns_[1] = layout.columns[1];
    base_columns_[0] = columns_[0].size();
    base_columns_[1] = columns_[1].size();
    for (int k = 2; k <= order_; ++k)
      for (int t = 0; t < 2; ++t)
        for (int a = 0; a < 3; ++a) {
          columns_[t].push_back(coefficients_.size());
          coefficients_.push_back({"C" + std::to_string(k) + "_" + (t == 0 ? "G" : "B") + "xyz"[a],
                                   t == 0 ? INCAL_GROUP_GRAVITY : INCAL_GROUP_MAGNETIC, INCAL_KIND_NONLINEAR, a});
        }
  }

  uint32_t Triads() const {
    return INCAL_TRIAD_BIT(INCAL_TRIAD_GRAVITY) | INCAL_TRIAD_BIT(INCAL_TRIAD_MAGNETIC);
  }
  const std::vector<Coefficient>& Coefficients() const { return coefficients_; }
  const std::vector<size_t>& Columns(int triad) const { return columns_[triad]; }

  std::vector<std::string> ConstantNames() const { return {"norm_g", "norm_b"}; }
  std::vector<double> Constants() const { return {norm_[0], norm_[1]}; }
  void SetConstants(const double* v) {
    for (int t = 0; t < 2; ++t) {
      if (!(v[t] > 0) || !std::isfinite(v[t]))
        throw incal::sdk::OptionError(std::string(t ? "norm_b" : "norm_g") + ": expected a positive normalisation");
      norm_[t] = v[t];
    }
  }
  // c = median raw norm of each triad over the dataset.
  void Prepare(const double* raw_g, const double* raw_b, size_t n) {
    for (int t = 0; t < 2; ++t) {
      const double* raw = t == 0 ? raw_g : raw_b;
      if (raw == nullptr || n == 0) continue;
      std::vector<double> norms(n);
      for (size_t s = 0; s < n; ++s) norms[s] = std::sqrt(raw[3 * s] * raw[3 * s] + raw[3 * s + 1] * raw[3 * s + 1] +
                                                          raw[3 * s + 2] * raw[3 * s + 2]);
      std::sort(norms.begin(), norms.end());
      const double m = n % 2 ? norms[n / 2] : 0.5 * (norms[n / 2 - 1] + norms[n / 2]);
      if (!(m > 0)) throw incal::sdk::OptionError("the raw readings of a triad are all zero; cannot normalise them");
      norm_[t] = m;
    }
  }

  void Nominal(double scale_g, double scale_b, double* p) const {
    std::fill(p, p + coefficients_.size(), 0.0);
    for (int i = 0; i < 3; ++i) {
      if (full_) {
        p[4 * i] = scale_g * norm_[0];
        p[12 + 4 * i] = scale_b * norm_[1];
      } else {
        p[i] = scale_g * norm_[0];
        p[6 + i] = scale_b * norm_[1];
      }
    }
  }

  template <typename T>
  void Correct(int triad, const T* c, const double* raw, T* out) const {
    const double inv = 1.0 / norm_[triad];
    const T* poly = c + base_columns_[triad];  // C2 (3), C3 (3), ...
    T u[3];
    for (int i = 0; i < 3; ++i) {
      const double s = raw[i] * inv;
      T v = full_ ? T(s) : c[3 + i] + c[i] * s;
      double power = s;
      for (int k = 2; k <= order_; ++k) {
        power *= s;
        v += poly[3 * (k - 2) + i] * power;
      }
      u[i] = v;
    }
    if (full_) {
      for (int i = 0; i < 3; ++i) out[i] = c[3 * i] * u[0] + c[3 * i + 1] * u[1] + c[3 * i + 2] * u[2] + c[9 + i];
      return;
    }
    T v[3];
    incal::models::ApplyL(c[6], c[7], c[8], u, v);
    if (triad == INCAL_TRIAD_GRAVITY) {
      for (int i = 0; i < 3; ++i) out[i] = v[i];
    } else if (exact_rotation_) {
      incal::models::ApplyExactRotation(c[9], c[10], c[11], v, out);
    } else {
      incal::models::ApplySmallAngleRotation(c[9], c[10], c[11], v, out);
    }
  }

  // The base model's normal form on x, with the normalisation folded into
  // the polynomial: Ck s^k = (Ck / c^k) x^k.
  void NormalForm(const double* p, incal_normal_form* out) const {
    for (int t = 0; t < 2; ++t) {
      incal_normal_form_triad* nt = &out->triad[t];
      const double inv = 1.0 / norm_[t];
      if (full_) {
        incal::models::SetFullMatrix(inv, p + 12 * t, nt);
      } else {
        incal::models::SetScaleBiasTriangular(p + 6 * t, p + 6 * t + 3, p + 12 + 3 * t, nt);
        for (int i = 0; i < 3; ++i) nt->poly[1][i] *= inv;
      }
      const double* poly = p + coefficients_.size() - 6 * (order_ - 1);  // C2_Gx ... C{order}_Bz
      double factor = inv;
      for (int k = 2; k <= order_; ++k) {
        factor *= inv;
        for (int i = 0; i < 3; ++i) nt->poly[k][i] = poly[6 * (k - 2) + 3 * t + i] * factor;
      }
      nt->power = static_cast<uint32_t>(order_);
    }
    out->alignment_form = full_ ? INCAL_ALIGNMENT_NONE
                                : exact_rotation_ ? INCAL_ALIGNMENT_EXACT : INCAL_ALIGNMENT_SMALL_ANGLE;
    if (!full_)
      for (int i = 0; i < 3; ++i) out->alignment[i] = p[18 + i];
  }

  // Hand-written Jacobian (small-angle rotation; the exact rotation uses Jets).
  // With M the matrix after u (L, R L, or M_G / M_B): d out / d (per-axis
  // term of axis i) = M[:, i] * (that term's derivative of u_i).
  bool EvaluateAnalytic(const incal_model_eval& r) const {
    if (jet_jacobian_ || exact_rotation_) return false;
    for (int t = 0; t < 2; ++t) {
      const double* raw = t == 0 ? r.raw_g : r.raw_b;
      double* out = t == 0 ? r.out_g : r.out_b;
      double* jac = t == 0 ? r.jac_g : r.jac_b;
      if (raw == nullptr || (out == nullptr && jac == nullptr)) continue;
      const std::vector<size_t>& cols = columns_[t];
      const size_t nc = cols.size(), base = base_columns_[t];
      const double inv = 1.0 / norm_[t];
      double c[incal::sdk::kMaxTriadColumns];
      for (size_t st = 0; st < r.n; ++st) {
        const double* ps = r.params + st * r.params_stride;
        for (size_t k = 0; k < nc; ++k) c[k] = ps[cols[k]];
        double s[3], u[3], dsk[3][6];  // dsk[i][k-2] = s_i^k
        for (int i = 0; i < 3; ++i) {
          s[i] = raw[3 * st + i] * inv;
          double v = full_ ? s[i] : c[3 + i] + c[i] * s[i], power = s[i];
          for (int k = 2; k <= order_; ++k) {
            power *= s[i];
            dsk[i][k - 2] = power;
            v += c[base + 3 * (k - 2) + i] * power;
          }
          u[i] = v;
        }
        double M[3][3];
        MatrixAfterU(t, c, M);
        if (out)
          for (int i = 0; i < 3; ++i) {
            const double mu = M[i][0] * u[0] + M[i][1] * u[1] + M[i][2] * u[2];
            out[3 * st + i] = full_ ? mu + c[9 + i] : mu;
          }
        if (!jac) continue;
        double* J = jac + 3 * nc * st;
        for (size_t k = 0; k < 3 * nc; ++k) J[k] = 0.0;
        for (int row = 0; row < 3; ++row) JacobianRow(t, row, c, s, u, M, dsk, base, J + row * nc);
      }
    }
    return true;
  }

 private:
  // Both helpers run per station inside EvaluateAnalytic's loop: inlined,
  // the split costs nothing (NormalEquations/polynomial benchmarks).
  // The matrix applied to u: the full matrix M, or R L (R = I for gravity,
  // the small-angle rotation for the magnetometer).
  __attribute__((always_inline)) void MatrixAfterU(int t, const double* c, double M[3][3]) const {
    if (full_) {
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) M[i][j] = c[3 * i + j];
      return;
    }
    const double L[3][3] = {{1, 0, 0}, {c[8], 1, 0}, {c[7], c[6], 1}};
    double R[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    if (t == 1) {
      const double q4 = c[9], q5 = c[10], q6 = c[11];
      const double Rm[3][3] = {{1, q4, -q5}, {-q4, 1, q6}, {q5, -q6, 1}};
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) R[i][j] = Rm[i][j];
    }
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) M[i][j] = R[i][0] * L[0][j] + R[i][1] * L[1][j] + R[i][2] * L[2][j];
  }

  // Row `row` of one station's compact Jacobian (zeroed by the caller).
  __attribute__((always_inline)) void JacobianRow(int t, int row, const double* c, const double s[3], const double u[3], const double M[3][3],
                   const double dsk[3][6], size_t base, double* jr) const {
    if (full_) {
      for (int j = 0; j < 3; ++j) jr[3 * row + j] = u[j];  // M_row,j
      jr[9 + row] = 1.0;                                    // b_row
    } else {
      for (int i = 0; i < 3; ++i) {
        jr[i] = M[row][i] * s[i];  // K_i
        jr[3 + i] = M[row][i];     // B_i
      }
      // L terms: dv/dq1 = (0,0,u1), dq2 = (0,0,u0), dq3 = (0,u0,0); then through R.
      const double R2 = t == 1 ? (row == 0 ? -c[10] : row == 1 ? c[11] : 1.0) : (row == 2 ? 1.0 : 0.0);
      const double R1 = t == 1 ? (row == 0 ? c[9] : row == 1 ? 1.0 : -c[11]) : (row == 1 ? 1.0 : 0.0);
      jr[6] = u[1] * R2;
      jr[7] = u[0] * R2;
      jr[8] = u[0] * R1;
      if (t == 1) {
        const double v[3] = {u[0], c[8] * u[0] + u[1], c[7] * u[0] + c[6] * u[1] + u[2]};
        jr[9] = row == 0 ? v[1] : row == 1 ? -v[0] : 0.0;   // Qr4
        jr[10] = row == 0 ? -v[2] : row == 2 ? v[0] : 0.0;  // Qr5
        jr[11] = row == 1 ? v[2] : row == 2 ? -v[1] : 0.0;  // Qr6
      }
    }
    for (int k = 2; k <= order_; ++k)
      for (int i = 0; i < 3; ++i) jr[base + 3 * (k - 2) + i] = M[row][i] * dsk[i][k - 2];
  }


  int order_ = 3;
  bool full_ = false, exact_rotation_ = false, jet_jacobian_ = false;
  double norm_[2] = {1.0, 1.0};
  std::vector<Coefficient> coefficients_;
  std::vector<size_t> columns_[2];
  size_t base_columns_[2] = {0, 0};
};

const char* const kOptionNames[] = {"order", "matrix", "rotation", "jacobian", nullptr};

}  // namespace

INCAL_MODEL_PLUGIN(Polynomial, "polynomial",
                   "per-axis polynomial sensor response on normalised readings, then the linear21 "
                   "(triangular) or full-matrix structure: 21 + 6(order-1) or 24 + 6(order-1) coefficients",
                   kOptionNames,
                   "order: 1..5 (default 3)\n"
                   "matrix: triangular | full (default triangular)\n"
                   "rotation: small-angle | exact, triangular only (default small-angle)\n"
                   "jacobian: analytic | jet (default analytic; jet is for checking; exact rotation uses jets)")
