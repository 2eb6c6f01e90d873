#include "jobs/invert_triad.h"

#include <cmath>

#include <Eigen/Dense>

#include "base/errors.h"

namespace incal {

// Raw readings r with model(r) = target, per station, batched Newton with a
// finite-difference 3x3 Jacobian in r.
// params: one coefficient vector per station (stride = the model's count).
// Truth the model cannot be inverted at (a scale of 0, say) is the config's
// doing: a config error naming it (and `where`, its path), never readings of
// inf or nan written as data.
void InvertTriad(const Model& m, const std::vector<double>& p, int triad, const std::vector<double>& target,
                 double raw_per_unit, const std::string& where, std::vector<double>* raw) {
  const size_t stride = m.num_parameters();
  const size_t n = target.size() / 3;
  raw->resize(3 * n);
  for (size_t i = 0; i < 3 * n; ++i) (*raw)[i] = target[i] * raw_per_unit;
  std::vector<double> out(3 * n), outd(3 * n), rd(3 * n);
  auto eval = [&](const std::vector<double>& r, std::vector<double>* o) {
    incal_model_eval q = TriadEvalRequest(triad, n, r.data(), o->data());
    q.params = p.data();
    q.params_stride = stride;
    m.Evaluate(q);
  };
  double worst = 0;
  for (int it = 0; it < 50; ++it) {
    eval(*raw, &out);
    worst = 0;
    for (size_t s = 0; s < n; ++s) {
      // Relative to the target, but for rates (zero at rest) to 1 rad/s.
      const double scale =
          Eigen::Map<const Eigen::Vector3d>(&target[3 * s]).norm() + (triad == INCAL_TRIAD_RATE ? 1.0 : 1e-300);
      for (int k = 0; k < 3; ++k) {
        const double misfit = std::fabs(out[3 * s + k] - target[3 * s + k]) / scale;
        // std::max drops a nan: a reading that is not finite is the worst misfit there is.
        worst = std::isfinite(misfit) && std::isfinite((*raw)[3 * s + k]) ? std::max(worst, misfit) : HUGE_VAL;
      }
    }
    if (worst < 1e-14) return;
    std::vector<Eigen::Matrix3d> J(n);
    for (int d = 0; d < 3; ++d) {
      rd = *raw;
      std::vector<double> h(n);
      for (size_t s = 0; s < n; ++s) {
        h[s] = 1e-6 * (Eigen::Map<const Eigen::Vector3d>(&(*raw)[3 * s]).norm() + 1.0);
        rd[3 * s + d] += h[s];
      }
      eval(rd, &outd);
      for (size_t s = 0; s < n; ++s)
        for (int k = 0; k < 3; ++k) J[s](k, d) = (outd[3 * s + k] - out[3 * s + k]) / h[s];
    }
    for (size_t s = 0; s < n; ++s) {
      Eigen::Vector3d e(out[3 * s] - target[3 * s], out[3 * s + 1] - target[3 * s + 1], out[3 * s + 2] - target[3 * s + 2]);
      Eigen::Vector3d step = J[s].partialPivLu().solve(e);
      for (int k = 0; k < 3; ++k) (*raw)[3 * s + k] -= step[k];
    }
  }
  if (!(worst <= 1e-10))
    throw ConfigError(where + ": truth: cannot invert model '" + m.name() + "' to raw " +
                      (triad == INCAL_TRIAD_GRAVITY ? "gravity" : triad == INCAL_TRIAD_MAGNETIC ? "magnetic" : "rate") +
                      " readings (relative residual " +
                      (std::isfinite(worst) ? std::to_string(worst) : std::string("not finite")) +
                      "); is a true coefficient (truth.values, truth.draw) zero or far from nominal?");
}

}  // namespace incal
