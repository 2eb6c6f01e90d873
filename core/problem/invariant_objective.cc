// The reference-free objective (docs/models.md, "Objectives"): per station
// the corrected magnitudes and the dip against the reference's, each with
// the exact derivative chained to the model's Jacobian.
#include "problem/invariant_objective.h"

#include <cmath>

#include "base/errors.h"
#include "incal/plugin_abi.h"

namespace incal {
namespace {

constexpr double kPi = 3.14159265358979323846;

class InvariantObjective : public Objective {
 public:
  InvariantObjective(const ReferenceField& ref, const ObjectiveSpec& spec, bool gravity, bool magnetic,
                     ReferenceEstimate estimate)
      : g_(ref.gravity), b_(ref.field_nT), dip_(ref.dip_deg * kPi / 180) {
    auto parameter = [&](bool on, const char* name, const char* unit, double value) -> long {
      if (!on) return -1;
      parameters_.push_back({name, unit, value});
      return static_cast<long>(parameters_.size() - 1);
    };
    index_[kGravity] = parameter(estimate.gravity, "G_ref", "gravity unit", ref.gravity);
    index_[kMagnetic] = parameter(estimate.field, "B_ref", "nT", ref.field_nT);
    index_[kDip] = parameter(estimate.dip, "dip_ref", "deg", ref.dip_deg);
    auto add = [&](Kind kind, ResidualGroup g) {
      if (index_[kind] >= 0) g.reference_columns.push_back(index_[kind]);
      groups_.push_back(g);
      kinds_.push_back(kind);
    };
    if (gravity)
      add(kGravity, {"gravity", INCAL_TRIAD_BIT(INCAL_TRIAD_GRAVITY), 1,
                     spec.sigma_gravity > 0 ? spec.sigma_gravity : ref.gravity, {}});
    if (magnetic)
      add(kMagnetic, {"magnetic", INCAL_TRIAD_BIT(INCAL_TRIAD_MAGNETIC), 1,
                      spec.sigma_magnetic > 0 ? spec.sigma_magnetic : ref.field_nT, {}});
    if (gravity && magnetic)  // dip in radians: one radian weighs like a relative magnitude error of 1
      add(kDip, {"dip", INCAL_TRIAD_BIT(INCAL_TRIAD_GRAVITY) | INCAL_TRIAD_BIT(INCAL_TRIAD_MAGNETIC), 1,
                 spec.sigma_dip_deg > 0 ? spec.sigma_dip_deg * kPi / 180 : 1.0, {}});
  }

  std::string name() const override { return "invariant"; }
  const std::vector<ResidualGroup>& groups() const override { return groups_; }
  const std::vector<ReferenceParameter>& reference_parameters() const override { return parameters_; }

  void Evaluate(size_t group, const size_t* /*stations*/, const ModelBatch& m, double* r, double* jac) const override {
    const double inv = 1.0 / groups_[group].sigma;
    const Kind kind = kinds_[group];
    const long e = index_[kind];
    const size_t width = GroupColumns(groups_[group], m);
    switch (kind) {
      case kGravity: Magnitude(m.n, m.out_g, m.jac_g, m.cols_g, width, e >= 0 ? m.reference[e] : g_, inv, r, jac); break;
      case kMagnetic: Magnitude(m.n, m.out_b, m.jac_b, m.cols_b, width, e >= 0 ? m.reference[e] : b_, inv, r, jac); break;
      default: Dip(m, width, e >= 0 ? m.reference[e] * kPi / 180 : dip_, inv, r, jac);
    }
    // The residual falls as the estimated reference rises (dip_ref in degrees).
    if (jac != nullptr && e >= 0)
      for (size_t i = 0; i < m.n; ++i) jac[i * width + width - 1] = -(kind == kDip ? kPi / 180 : 1.0) * inv;
  }

 private:
  enum Kind { kGravity, kMagnetic, kDip };

  // r = (|v| - total) / sigma, dr/dp = (v / |v|)^T dv/dp / sigma.
  static void Magnitude(size_t n, const double* v, const double* J, size_t cols, size_t width, double total, double inv,
                        double* r, double* jac) {
    for (size_t i = 0; i < n; ++i) {
      const double* x = v + 3 * i;
      const double norm = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
      if (!(norm > 0)) throw DataError("a corrected vector is zero: its magnitude has no derivative");
      r[i] = (norm - total) * inv;
      if (jac == nullptr) continue;
      const double u[3] = {x[0] / norm * inv, x[1] / norm * inv, x[2] / norm * inv};
      const double* j = J + 3 * cols * i;
      double* row = jac + width * i;
      for (size_t c = 0; c < cols; ++c) row[c] = u[0] * j[c] + u[1] * j[cols + c] + u[2] * j[2 * cols + c];
    }
  }

  // dip = atan2(G.F, |G x F|); d dip/dG = (F - (G.F) G/|G|^2) / |G x F|, and
  // symmetrically for F. Jacobian columns: the gravity triad's, then the
  // magnetic triad's.
  void Dip(const ModelBatch& m, size_t width, double dip_ref, double inv, double* r, double* jac) const {
    const size_t cg = m.cols_g, cb = m.cols_b;
    for (size_t i = 0; i < m.n; ++i) {
      const double* g = m.out_g + 3 * i;
      const double* b = m.out_b + 3 * i;
      const double gb = g[0] * b[0] + g[1] * b[1] + g[2] * b[2];
      const double cx = g[1] * b[2] - g[2] * b[1], cy = g[2] * b[0] - g[0] * b[2], cz = g[0] * b[1] - g[1] * b[0];
      const double cross = std::sqrt(cx * cx + cy * cy + cz * cz);
      if (!(cross > 0)) throw DataError("corrected gravity and field are parallel: the dip has no derivative");
      r[i] = (std::atan2(gb, cross) - dip_ref) * inv;
      if (jac == nullptr) continue;
      const double gg = g[0] * g[0] + g[1] * g[1] + g[2] * g[2], bb = b[0] * b[0] + b[1] * b[1] + b[2] * b[2];
      double dg[3], db[3];
      for (int k = 0; k < 3; ++k) {
        dg[k] = (b[k] - gb / gg * g[k]) / cross * inv;
        db[k] = (g[k] - gb / bb * b[k]) / cross * inv;
      }
      double* row = jac + width * i;
      const double* jg = m.jac_g + 3 * cg * i;
      const double* jb = m.jac_b + 3 * cb * i;
      for (size_t c = 0; c < cg; ++c) row[c] = dg[0] * jg[c] + dg[1] * jg[cg + c] + dg[2] * jg[2 * cg + c];
      for (size_t c = 0; c < cb; ++c) row[cg + c] = db[0] * jb[c] + db[1] * jb[cb + c] + db[2] * jb[2 * cb + c];
    }
  }

  double g_, b_, dip_;
  std::vector<ReferenceParameter> parameters_;
  long index_[3] = {-1, -1, -1};  // per Kind: its reference parameter, or -1
  std::vector<ResidualGroup> groups_;
  std::vector<Kind> kinds_;
};

}  // namespace

std::unique_ptr<Objective> MakeInvariantObjective(const ReferenceField& reference, const ObjectiveSpec& spec,
                                                  bool gravity, bool magnetic, ReferenceEstimate estimate) {
  return std::make_unique<InvariantObjective>(reference, spec, gravity, magnetic, estimate);
}

}  // namespace incal
