// What each stand position tells a fit (docs/design.md, "The criterion"):
// the linearised information of one position's readings about the free
// coefficients, and what a coefficient covariance leaves in the computed
// DEV, RB and AZIM at each position.
//
// The positions are simulated without noise at the model's nominal
// coefficients and prepared exactly as a fit prepares them (PrepareFit:
// fixed coefficients, unused triads, temperature terms), with the
// objective's sigmas set to the configured sensor noise. A position's block
// is then the Jacobian of its residuals in units of that noise, and the
// information of a schedule is the sum of its blocks' J^T J: the inverse of
// the covariance a fit of noisy readings at those positions reports.
#ifndef INCAL_JOBS_STAND_INFORMATION_H_
#define INCAL_JOBS_STAND_INFORMATION_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "geometry/geometry.h"
#include "jobs/design_config.h"
#include "plugin_host/plugin_registry.h"

namespace incal {

// Predicted RMS over the candidate positions of the angle error the
// coefficients' uncertainty leaves (calibration), and with one reading's
// sensor noise added (validation: what a held-out station shows). RB and
// AZIM over inclinations 5-175 deg, as the fit's statistics.
struct AnglePrediction {
  double dev_deg = 0, rb_deg = 0, azim_deg = 0;
  double dev_validation_deg = 0, rb_validation_deg = 0, azim_validation_deg = 0;
  bool has_azimuth = false;
};

struct SchedulePrediction {
  bool determined = false;   // the information is positive definite
  Eigen::MatrixXd covariance;  // of the free coefficients (determined only)
  Eigen::VectorXd sigma;       // its diagonal's square roots, in each coefficient's unit
  AnglePrediction angles;
};

class StandInformation {
 public:
  // `what` names the positions in messages (the candidates, a schedule file).
  StandInformation(const DesignConfig& config, const PluginRegistry& plugins, const std::vector<StandAngles>& at,
                   const std::vector<double>& temp_c, const std::string& what);

  size_t size() const { return blocks_.size(); }
  size_t num_free() const { return names_.size(); }
  size_t rows_per_position() const { return rows_; }
  const std::vector<std::string>& names() const { return names_; }  // free coefficients
  const std::vector<std::string>& units() const { return units_; }
  // Per free coefficient, the sigma at which the fit calls it weak.
  const std::vector<double>& weak_limits() const { return weak_limits_; }
  // Whether AZIM is predicted: both triads, and positions at 5-175 deg.
  bool has_azimuth() const;
  // Position i's residual Jacobian in noise units (rows x free).
  const Eigen::MatrixXd& Block(size_t i) const { return blocks_[i]; }
  // sum over `positions` of weight * J_i^T J_i.
  Eigen::MatrixXd Information(const std::vector<size_t>& positions, double weight) const;
  // sum over the positions (5-175 deg) of g g^T, g the AZIM gradient over
  // the free coefficients: the predicted mean AZIM variance is trace(C H) / n.
  Eigen::MatrixXd AzimuthWeight() const;
  // Sigmas and angle errors of information m, angles over these positions
  // (without `angles`: the sigmas only, for searches that judge nothing else).
  SchedulePrediction Predict(const Eigen::MatrixXd& m, bool angles = true) const;

 private:
  std::vector<Eigen::MatrixXd> blocks_;
  // Per position, the gradient of DEV, RB and AZIM (deg) over the free
  // coefficients; tf/azi empty near vertical. And one reading's noise
  // variance in each angle.
  struct AngleGradients {
    Eigen::VectorXd dev, rb, azim;
    bool has_rb = false, has_azim = false;
    double noise_dev = 0, noise_rb = 0, noise_azim = 0;
  };
  std::vector<AngleGradients> gradients_;
  size_t rows_ = 0;
  std::vector<std::string> names_, units_;
  std::vector<double> weak_limits_;
};

}  // namespace incal

#endif  // INCAL_JOBS_STAND_INFORMATION_H_
