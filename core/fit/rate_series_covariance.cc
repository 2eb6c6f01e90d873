#include "fit/rate_series_covariance.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

namespace incal {

size_t RateScaleColumn(const Model& model, int axis) {
  for (size_t c : model.columns(INCAL_TRIAD_RATE))
    if (model.kind(c) == INCAL_KIND_SCALE && model.axis(c) == axis) return c;
  return model.num_parameters();
}

RateCovariance RateSeriesCovariance(const Model& model, const ParameterMap& map, const MotionJacobian& J, double noise,
                                    const std::vector<double>& full, const Eigen::Vector3d& b0,
                                    const Eigen::Vector3d* b0_variance,
                                    const std::function<MotionJacobian(const ParameterMap&)>& jacobian_with_bias) {
  RateCovariance out;
  out.sigma.assign(full.size(), 0.0);
  const size_t P = map.num_free;
  const std::vector<size_t>& cols = model.columns(INCAL_TRIAD_RATE);
  const Eigen::VectorXd scale = J.colwise().norm().transpose().cwiseMax(1e-300);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J * scale.cwiseInverse().asDiagonal(), Eigen::ComputeThinV);
  const Eigen::VectorXd sv = svd.singularValues();
  out.full_rank = sv.size() > 0 && sv(sv.size() - 1) > 1e-9 * sv(0);
  if (!out.full_rank) {
    Eigen::Index i = 0;
    svd.matrixV().col(P - 1).cwiseAbs().maxCoeff(&i);
    for (size_t c = 0; c < map.free_index.size(); ++c)
      if (map.free_index[c] == i) out.weakest = model.parameter_names()[c];
    return out;
  }
  // The covariance of (free coefficients, b0).
  const Eigen::MatrixXd jtj_inv = scale.cwiseInverse().asDiagonal() * svd.matrixV() *
                                  sv.cwiseAbs2().cwiseInverse().asDiagonal() * svd.matrixV().transpose() *
                                  scale.cwiseInverse().asDiagonal();
  Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(P + 3, P + 3);
  cov.topLeftCorner(P, P) = noise * noise * jtj_inv;
  if (b0_variance) {
    // theta = theta* - A db0, A = (J'J)^-1 J' J_b0, J_b0 = dr/db0 = -J_B diag(K)
    // (dw/db0 = -K dw/dB): b0's error adds A Var(b0) A'.
    ParameterMap with_bias = map;
    with_bias.base = full;
    with_bias.num_free = 0;
    for (size_t i = 0; i < full.size(); ++i)
      with_bias.free_index[i] =
          std::find(cols.begin(), cols.end(), i) != cols.end() ? static_cast<int>(with_bias.num_free++) : -1;
    const MotionJacobian Jb = jacobian_with_bias(with_bias);
    Eigen::MatrixXd J_b0 = Eigen::MatrixXd::Zero(J.rows(), 3);
    for (size_t c : cols)
      if (model.kind(c) == INCAL_KIND_BIAS && model.axis(c) >= 0)
        J_b0.col(model.axis(c)) = -full[RateScaleColumn(model, model.axis(c))] * Jb.col(with_bias.free_index[c]);
    const Eigen::MatrixXd A = jtj_inv * J.transpose() * J_b0;
    const Eigen::Matrix3d S = b0_variance->asDiagonal();
    cov.topLeftCorner(P, P) += A * S * A.transpose();
    cov.block(0, P, P, 3) = -A * S;
    cov.block(P, 0, 3, P) = -S * A.transpose();
    cov.bottomRightCorner(3, 3) = S;
  }
  // The reported bias B = B_fit - K b0 (u = K (raw - b0) + B_fit = K raw + B).
  for (size_t c : cols) {
    Eigen::VectorXd g = Eigen::VectorXd::Zero(P + 3);
    const int f = map.free_index[c];
    if (f >= 0) g[f] = 1;
    if (model.kind(c) == INCAL_KIND_BIAS && model.axis(c) >= 0) {
      const int a = model.axis(c);
      const size_t kc = RateScaleColumn(model, a);
      if (map.free_index[kc] >= 0) g[map.free_index[kc]] = -b0[a];
      g[P + a] = -full[kc];
    }
    out.sigma[c] = std::sqrt(std::max(0.0, g.dot(cov * g)));
  }
  return out;
}

}  // namespace incal
