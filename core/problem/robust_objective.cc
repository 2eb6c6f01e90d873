#include "problem/robust_objective.h"

#include <cmath>

#include "incal/plugin_abi.h"

namespace incal {
namespace {

class RobustObjective : public Objective {
 public:
  RobustObjective(const Objective& base, const LossSpec& loss, std::vector<double> scales)
      : base_(base), cauchy_(loss.kind == LossKind::kCauchy), scales_(std::move(scales)) {}

  std::string name() const override { return base_.name(); }
  const std::vector<ResidualGroup>& groups() const override { return base_.groups(); }
  const std::vector<ReferenceParameter>& reference_parameters() const override { return base_.reference_parameters(); }

  void Evaluate(size_t group, const size_t* stations, const ModelBatch& batch, double* r, double* jac) const override {
    base_.Evaluate(group, stations, batch, r, jac);
    const int rows = base_.groups()[group].rows_per_station;
    const size_t cols = jac ? GroupColumns(base_.groups()[group], batch) : 0;
    const double a2 = scales_[group] * scales_[group];
    for (size_t i = 0; i < batch.n; ++i) {
      double* f = r + i * rows;
      double s = 0;
      for (int k = 0; k < rows; ++k) s += f[k] * f[k];
      double w, beta;  // r <- w f ; J <- w (J + beta f f^T J)
      Weights(s, a2, &w, &beta);
      if (jac) {
        double* J = jac + i * rows * cols;
        for (size_t c = 0; c < cols; ++c) {
          double ftj = 0;
          for (int k = 0; k < rows; ++k) ftj += f[k] * J[k * cols + c];
          for (int k = 0; k < rows; ++k) J[k * cols + c] = w * (J[k * cols + c] + beta * f[k] * ftj);
        }
      }
      for (int k = 0; k < rows; ++k) f[k] *= w;
    }
  }

 private:
  void Weights(double s, double a2, double* w, double* beta) const {
    if (!cauchy_) {
      if (s <= a2) {
        *w = 1.0, *beta = 0.0;
        return;
      }
      const double a = std::sqrt(a2), rs = std::sqrt(s);
      const double rho = 2 * a * rs - a2, rho1 = a / rs;
      *w = std::sqrt(rho / s);
      *beta = (s * rho1 / rho - 1.0) / s;
      return;
    }
    const double u = s / a2;
    if (u < 1e-8) {  // series: rho = s (1 - u/2 + ...), s rho'/rho - 1 = -u/2 + ...
      *w = std::sqrt(1.0 - 0.5 * u);
      *beta = -0.5 / a2;
      return;
    }
    const double rho = a2 * std::log1p(u), rho1 = 1.0 / (1.0 + u);
    *w = std::sqrt(rho / s);
    *beta = (s * rho1 / rho - 1.0) / s;
  }

  const Objective& base_;
  bool cauchy_;
  std::vector<double> scales_;
};

}  // namespace

std::unique_ptr<Objective> MakeRobustObjective(const Objective& base, const LossSpec& loss,
                                               std::vector<double> scale_per_group) {
  return std::make_unique<RobustObjective>(base, loss, std::move(scale_per_group));
}

}  // namespace incal
