// The reference objective: corrected vectors against the stand's reference
// vectors, g_ref = G u and b_ref = B (cos dip n + sin dip d) per station,
// with G, B and the dip optionally estimated (`objective.estimate`). The
// invariant fit's start uses the same residuals against given vectors.
#include "problem/reference_objective.h"

#include <algorithm>
#include <cmath>

#include "base/errors.h"
#include "base/parallel_for.h"
#include "data/stand_directions.h"
#include "incal/plugin_abi.h"

namespace incal {

namespace {

constexpr double kDegree = 3.14159265358979323846 / 180;

class ReferenceObjective : public Objective {
 public:
  ReferenceObjective(const ReferenceObjective&) = delete;
  ReferenceObjective& operator=(const ReferenceObjective&) = delete;
  // u: unit down per station (gravity); n, d: unit north-horizontal and
  // down for the field (3 per dataset station each, empty without the
  // triad; d empty with both triads: it is u).
  ReferenceObjective(std::string name, double G, double B, double dip_deg, double sigma_g, double sigma_b,
                     std::vector<double> u, std::vector<double> n, std::vector<double> d, ReferenceEstimate estimate)
      : name_(std::move(name)), u_(std::move(u)), n_(std::move(n)), d_own_(std::move(d)),
        d_(d_own_.empty() && !n_.empty() ? u_ : d_own_) {
    auto parameter = [&](bool on, const char* name, const char* unit, double value, long* index) {
      if (!on) return;
      *index = static_cast<long>(parameters_.size());
      parameters_.push_back({name, unit, value});
    };
    parameter(estimate.gravity, "G_ref", "gravity unit", G, &gi_);
    parameter(estimate.field, "B_ref", "nT", B, &bi_);
    parameter(estimate.dip, "dip_ref", "deg", dip_deg, &di_);
    values_[0] = G, values_[1] = B, values_[2] = dip_deg;
    if (!u_.empty()) {
      groups_.push_back({"gravity", INCAL_TRIAD_BIT(INCAL_TRIAD_GRAVITY), 3, sigma_g, {}});
      if (gi_ >= 0) groups_.back().reference_columns.push_back(gi_);
      kinds_.push_back(INCAL_TRIAD_GRAVITY);
    }
    if (!n_.empty()) {
      groups_.push_back({"magnetic", INCAL_TRIAD_BIT(INCAL_TRIAD_MAGNETIC), 3, sigma_b, {}});
      if (bi_ >= 0) groups_.back().reference_columns.push_back(bi_);
      if (di_ >= 0) groups_.back().reference_columns.push_back(di_);
      kinds_.push_back(INCAL_TRIAD_MAGNETIC);
    }
  }

  std::string name() const override { return name_; }
  const std::vector<ResidualGroup>& groups() const override { return groups_; }
  const std::vector<ReferenceParameter>& reference_parameters() const override { return parameters_; }

  void Evaluate(size_t group, const size_t* stations, const ModelBatch& b, double* r, double* jac) const override {
    const int triad = kinds_[group];
    const bool gravity = triad == INCAL_TRIAD_GRAVITY;
    const double inv = 1.0 / groups_[group].sigma;
    const double G = gi_ >= 0 ? b.reference[gi_] : values_[0], B = bi_ >= 0 ? b.reference[bi_] : values_[1];
    const double dip = (di_ >= 0 ? b.reference[di_] : values_[2]) * kDegree;
    const double c = std::cos(dip), s = std::sin(dip);
    const double* out = gravity ? b.out_g : b.out_b;
    const double* J = gravity ? b.jac_g : b.jac_b;
    const size_t cols = gravity ? b.cols_g : b.cols_b, width = GroupColumns(groups_[group], b);
    for (size_t i = 0; i < b.n; ++i) {
      const size_t st = stations[i];
      for (int k = 0; k < 3; ++k) {
        const double ref = gravity ? G * u_[3 * st + k] : B * (c * n_[3 * st + k] + s * d_[3 * st + k]);
        r[3 * i + k] = (out[3 * i + k] - ref) * inv;
        if (jac == nullptr) continue;
        double* row = jac + (3 * i + k) * width;
        const double* m = J + (3 * i + k) * cols;
        for (size_t q = 0; q < cols; ++q) row[q] = m[q] * inv;
        // Reference columns: -d ref / d parameter.
        size_t e = cols;
        if (gravity) {
          if (gi_ >= 0) row[e++] = -u_[3 * st + k] * inv;
          continue;
        }
        if (bi_ >= 0) row[e++] = -(c * n_[3 * st + k] + s * d_[3 * st + k]) * inv;
        if (di_ >= 0) row[e++] = -B * (-s * n_[3 * st + k] + c * d_[3 * st + k]) * kDegree * inv;
      }
    }
  }

 private:
  std::string name_;
  std::vector<double> u_, n_, d_own_;
  const std::vector<double>& d_;  // d_own_, or u_ (so not copyable)
  std::vector<ReferenceParameter> parameters_;
  long gi_ = -1, bi_ = -1, di_ = -1;
  double values_[3] = {0, 0, 0};
  std::vector<ResidualGroup> groups_;
  std::vector<int> kinds_;
};

}  // namespace

std::unique_ptr<Objective> MakeReferenceObjective(const Dataset& data, const ReferenceField& ref,
                                                  const ObjectiveSpec& spec, bool gravity, bool magnetic,
                                                  ReferenceEstimate estimate, int threads,
                                                  StandDirectionArrays* directions) {
  if (!data.has_angles) throw DataError(data.path + ": the reference objective needs stand angles (inc, tf, azi)");
  StandDirectionArrays own;
  const size_t n = 3 * data.size();
  if (!directions || directions->down.size() != n || (magnetic && directions->north.size() != n)) {
    own = AllStandDirections(data, ref.declination_deg, true, magnetic, threads);
    directions = &own;
  }
  // u is down for the accelerometer; the magnetometer alone keeps down as d.
  std::vector<double> north = magnetic ? std::move(directions->north) : std::vector<double>();
  std::vector<double> u, d;
  if (gravity) u = std::move(directions->down);
  else if (magnetic) d = std::move(directions->down);
  return std::make_unique<ReferenceObjective>(
      "reference", ref.gravity, ref.field_nT, ref.dip_deg, spec.sigma_gravity > 0 ? spec.sigma_gravity : ref.gravity,
      spec.sigma_magnetic > 0 ? spec.sigma_magnetic : ref.field_nT, std::move(u), std::move(north), std::move(d),
      estimate);
}

std::unique_ptr<Objective> MakeTargetObjective(std::vector<double> gravity_targets, std::vector<double> magnetic_targets,
                                               double sigma_gravity, double sigma_magnetic) {
  // A unit "field" along the target with dip 0: b_ref = n.
  std::vector<double> d(magnetic_targets.size(), 0.0);
  return std::make_unique<ReferenceObjective>("start", 1.0, 1.0, 0.0, sigma_gravity, sigma_magnetic,
                                              std::move(gravity_targets), std::move(magnetic_targets), std::move(d),
                                              ReferenceEstimate{});
}

}  // namespace incal
