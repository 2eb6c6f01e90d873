#include "incal/errors.h"
#include "incal/objective.h"
#include "incal/plugin_abi.h"

namespace incal {
namespace {

class ReferenceObjective : public Objective {
 public:
  ReferenceObjective(const Dataset& data, const ReferenceField& ref, const ObjectiveSpec& spec, bool gravity,
                     bool magnetic) {
    if (!data.has_angles) throw DataError(data.path + ": the reference objective needs stand angles (inc, tf, azi)");
    if (gravity) {
      groups_.push_back({"gravity", INCAL_TRIAD_BIT(INCAL_TRIAD_GRAVITY), 3,
                         spec.sigma_gravity > 0 ? spec.sigma_gravity : ref.gravity});
      kinds_.push_back(INCAL_TRIAD_GRAVITY);
    }
    if (magnetic) {
      groups_.push_back({"magnetic", INCAL_TRIAD_BIT(INCAL_TRIAD_MAGNETIC), 3,
                         spec.sigma_magnetic > 0 ? spec.sigma_magnetic : ref.field_nT});
      kinds_.push_back(INCAL_TRIAD_MAGNETIC);
    }
    ref_[0].resize(3 * data.size());
    ref_[1].resize(3 * data.size());
    for (size_t s = 0; s < data.size(); ++s) {
      const Eigen::Vector3d g = ForwardGravity(data.angles[s], ref), b = ForwardMagnetic(data.angles[s], ref);
      for (int k = 0; k < 3; ++k) {
        ref_[0][3 * s + k] = g[k];
        ref_[1][3 * s + k] = b[k];
      }
    }
  }

  std::string name() const override { return "reference"; }
  const std::vector<ResidualGroup>& groups() const override { return groups_; }

  void Evaluate(size_t group, const size_t* stations, const ModelBatch& b, double* r, double* jac) const override {
    const int triad = kinds_[group];
    const double inv = 1.0 / groups_[group].sigma;
    const double* out = triad == INCAL_TRIAD_GRAVITY ? b.out_g : b.out_b;
    const std::vector<double>& ref = ref_[triad];
    for (size_t i = 0; i < b.n; ++i) {
      const size_t s = stations[i];
      for (int k = 0; k < 3; ++k) r[3 * i + k] = (out[3 * i + k] - ref[3 * s + k]) * inv;
    }
    if (jac == nullptr) return;
    const double* j = triad == INCAL_TRIAD_GRAVITY ? b.jac_g : b.jac_b;
    const size_t m = 3 * b.n * (triad == INCAL_TRIAD_GRAVITY ? b.cols_g : b.cols_b);
    for (size_t i = 0; i < m; ++i) jac[i] = j[i] * inv;
  }

 private:
  std::vector<ResidualGroup> groups_;
  std::vector<int> kinds_;
  std::vector<double> ref_[2];
};

}  // namespace

std::unique_ptr<Objective> MakeReferenceObjective(const Dataset& data, const ReferenceField& reference,
                                                  const ObjectiveSpec& spec, bool gravity, bool magnetic) {
  return std::make_unique<ReferenceObjective>(data, reference, spec, gravity, magnetic);
}

}  // namespace incal
