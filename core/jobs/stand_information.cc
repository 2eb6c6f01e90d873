#include "jobs/stand_information.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "base/errors.h"
#include "fit/fit.h"
#include "fit/fit_stages.h"
#include "fit/weak_coefficients.h"
#include "jobs/simulate.h"
#include "plugin_host/coefficient_units.h"
#include "problem/covariance.h"
#include "problem/least_squares_problem.h"

namespace incal {
namespace {

constexpr double kMinInclinationDeg = 5.0;  // RB and AZIM statistics, as the fit's default

// The positions as a noise-free dataset of a tool with the nominal model.
std::shared_ptr<Dataset> NominalReadings(const DesignConfig& c, const PluginRegistry& plugins,
                                         const std::vector<StandAngles>& at, const std::vector<double>& temp_c,
                                         const std::string& what) {
  SimulationConfig s;
  s.config_path = c.config_path;
  s.output_dir = c.output_dir;
  s.reference = c.fit.reference;
  s.model = c.fit.model;
  s.raw_per_unit_g = c.raw_per_unit_g;
  s.raw_per_unit_b = c.raw_per_unit_b;
  s.draw = TruthDraw{0, 0, 0, 0, 0, 0};
  s.schedule.kind = ScheduleKind::kFile;
  s.schedule.positions = at;
  s.schedule.temp_c = temp_c;
  s.noise_g = s.noise_b = s.noise_stand_deg = 0;
  auto d = std::make_shared<Dataset>(Simulate(s, plugins).data);
  d->path = what;
  return d;
}

// d angle / d (G, B) by central differences (deg per unit); empty where the
// angle is undefined.
struct VectorGradient {
  Eigen::Matrix<double, 6, 1> dev, rb, azim;
  bool has_rb = true, has_azim = true;
};
VectorGradient AngleGradient(const Eigen::Vector3d& g, const Eigen::Vector3d& b, bool magnetic) {
  VectorGradient out;
  const double hg = 1e-6 * g.norm(), hb = 1e-6 * std::max(b.norm(), 1e-300);
  for (int k = 0; k < 6; ++k) {
    Eigen::Vector3d gp = g, gm = g, bp = b, bm = b;
    const double h = k < 3 ? hg : hb;
    (k < 3 ? gp[k] : bp[k - 3]) += h;
    (k < 3 ? gm[k] : bm[k - 3]) -= h;
    const ComputedAngles p = magnetic ? InverseAngles(gp, bp) : InverseAngles(gp);
    const ComputedAngles m = magnetic ? InverseAngles(gm, bm) : InverseAngles(gm);
    out.dev[k] = (p.inc_deg - m.inc_deg) / (2 * h);
    if (p.tf_deg && m.tf_deg)
      out.rb[k] = WrapDegrees180(*p.tf_deg - *m.tf_deg) / (2 * h);
    else
      out.has_rb = false;
    if (p.azi_deg && m.azi_deg)
      out.azim[k] = WrapDegrees180(*p.azi_deg - *m.azi_deg) / (2 * h);
    else
      out.has_azim = false;
  }
  return out;
}

}  // namespace

StandInformation::StandInformation(const DesignConfig& c, const PluginRegistry& plugins,
                                   const std::vector<StandAngles>& at, const std::vector<double>& temp_c,
                                   const std::string& what) {
  std::shared_ptr<Dataset> data = NominalReadings(c, plugins, at, temp_c, what);
  FitConfig fc = c.fit;
  fc.objective.sigma_gravity = c.noise_g;
  fc.objective.sigma_magnetic = c.noise_b;
  FitResult r;
  const FitSetup setup = PrepareFit(fc, plugins, data, &r);
  const std::unique_ptr<LeastSquaresProblem> problem = setup.Problem(*setup.objective, setup.map);
  const std::vector<double> x = setup.map.ToFree(r.prepared.initial);
  const size_t p = problem->num_parameters(), P = setup.model->num_parameters();
  rows_ = problem->residuals_per_station();
  for (size_t i = 0; i < setup.table.names.size(); ++i)
    if (setup.map.free_index[i] >= 0) {
      names_.push_back(setup.table.names[i]);
      units_.push_back(CoefficientUnit(setup.table.kinds[i], setup.table.groups[i], static_cast<int>(i / P), fc.reference));
    }
  weak_limits_ = WeakSigmaLimits(setup.table, setup.map, r.prepared.initial, P, fc.reference, fc.weak_limits,
                                 setup.temperature_span);

  // Which block rows are which vector component, scaled back to physical units.
  std::vector<int> component(rows_, -1);  // 0-2 gravity, 3-5 magnetic
  std::vector<double> sigma(rows_, 0);
  size_t row = 0;
  for (const ResidualGroup& g : r.prepared.residual_groups)
    for (int k = 0; k < g.rows_per_station; ++k, ++row) {
      if (g.name == "gravity" || g.name == "magnetic") component[row] = (g.name == "magnetic" ? 3 : 0) + k;
      sigma[row] = g.sigma;
    }
  const bool magnetic = setup.uses_magnetic && setup.uses_gravity;
  const double noise[6] = {c.noise_g, c.noise_g, c.noise_g, c.noise_b, c.noise_b, c.noise_b};

  std::vector<double> jac(rows_ * p);
  blocks_.reserve(data->size());
  gradients_.reserve(data->size());
  for (size_t s = 0; s < data->size(); ++s) {
    problem->StationBlock(x.data(), s, 1, nullptr, jac.data());
    blocks_.push_back(Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
        jac.data(), rows_, p));
    AngleGradients a;
    a.dev = a.rb = a.azim = Eigen::VectorXd::Zero(p);
    if (setup.uses_gravity) {
      const StandAngles& stand = data->angles[s];
      const VectorGradient v = AngleGradient(ForwardGravity(stand, fc.reference),
                                             magnetic ? ForwardMagnetic(stand, fc.reference) : Eigen::Vector3d::Zero(),
                                             magnetic);
      const bool level = stand.inc_deg >= kMinInclinationDeg && stand.inc_deg <= 180 - kMinInclinationDeg;
      a.has_rb = v.has_rb && level;
      a.has_azim = magnetic && v.has_azim && level;
      for (size_t k = 0; k < rows_; ++k) {
        if (component[k] < 0) continue;
        const auto dv = blocks_.back().row(k).transpose() * sigma[k];  // d component / d coefficients
        const int q = component[k];
        a.dev += v.dev[q] * dv;
        a.noise_dev += std::pow(v.dev[q] * noise[q], 2);
        if (a.has_rb) a.rb += v.rb[q] * dv, a.noise_rb += std::pow(v.rb[q] * noise[q], 2);
        if (a.has_azim) a.azim += v.azim[q] * dv, a.noise_azim += std::pow(v.azim[q] * noise[q], 2);
      }
    }
    gradients_.push_back(std::move(a));
  }
}

Eigen::MatrixXd StandInformation::Information(const std::vector<size_t>& positions, double weight) const {
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(num_free(), num_free());
  for (size_t i : positions) m.selfadjointView<Eigen::Lower>().rankUpdate(blocks_[i].transpose(), weight);
  return m.selfadjointView<Eigen::Lower>();
}

bool StandInformation::has_azimuth() const {
  return std::any_of(gradients_.begin(), gradients_.end(), [](const AngleGradients& a) { return a.has_azim; });
}

Eigen::MatrixXd StandInformation::AzimuthWeight() const {
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(num_free(), num_free());
  for (const AngleGradients& a : gradients_)
    if (a.has_azim) h.noalias() += a.azim * a.azim.transpose();
  return h;
}

SchedulePrediction StandInformation::Predict(const Eigen::MatrixXd& m, bool angles) const {
  SchedulePrediction out;
  Eigen::MatrixXd cov;
  if (!InvertPositiveDefinite(m, &cov)) return out;
  out.determined = true;
  out.sigma = cov.diagonal().cwiseMax(0).cwiseSqrt();
  out.covariance = std::move(cov);
  if (!angles) return out;
  double dev = 0, rb = 0, azim = 0, ndev = 0, nrb = 0, nazim = 0;
  size_t n = 0, n_level = 0, n_azim = 0;
  for (const AngleGradients& a : gradients_) {
    const Eigen::MatrixXd& cov = out.covariance;
    dev += a.dev.dot(cov * a.dev), ndev += a.noise_dev, ++n;
    if (a.has_rb) rb += a.rb.dot(cov * a.rb), nrb += a.noise_rb, ++n_level;
    if (a.has_azim) azim += a.azim.dot(cov * a.azim), nazim += a.noise_azim, ++n_azim;
  }
  AnglePrediction& p = out.angles;
  auto rms = [](double ss, size_t k) { return k ? std::sqrt(ss / k) : 0.0; };
  p.dev_deg = rms(dev, n), p.rb_deg = rms(rb, n_level), p.azim_deg = rms(azim, n_azim);
  p.dev_validation_deg = rms(dev + ndev, n), p.rb_validation_deg = rms(rb + nrb, n_level);
  p.azim_validation_deg = rms(azim + nazim, n_azim);
  p.has_azimuth = n_azim > 0;
  return out;
}

}  // namespace incal
