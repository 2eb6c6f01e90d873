#include "jobs/tumble_series.h"

#include <cmath>
#include <cstdio>

#include <Eigen/Geometry>

#include "jobs/invert_triad.h"

namespace incal {
namespace {

Eigen::Vector3d RandomAxis(std::mt19937_64& rng) {
  std::normal_distribution<double> n01(0.0, 1.0);
  Eigen::Vector3d a(n01(rng), n01(rng), n01(rng));
  return a.normalized();
}

}  // namespace

Dataset SimulateTumble(const Model& model, const std::vector<double>& truth, const TumbleSpec& spec,
                       std::mt19937_64& rng, const std::string& where) {
  const double dt = 1.0 / spec.rate_hz;
  std::uniform_real_distribution<double> turn(spec.turn_min_deg * M_PI / 180, spec.turn_max_deg * M_PI / 180);
  std::normal_distribution<double> n01(0.0, 1.0);
  const Eigen::Vector3d up(0, 0, spec.gravity);  // specific force at rest, world axes
  std::vector<double> t, g, w;
  auto sample = [&](const Eigen::Quaterniond& body_to_world, const Eigen::Vector3d& rate) {
    t.push_back(static_cast<double>(t.size()) * dt);
    const Eigen::Vector3d f = body_to_world.conjugate() * up;
    for (int i = 0; i < 3; ++i) g.push_back(f[i] + spec.noise_g * n01(rng)), w.push_back(rate[i] + spec.noise_w * n01(rng));
  };
  auto still = [&](const Eigen::Quaterniond& q, double seconds) {
    for (long k = 0, n = std::lround(seconds * spec.rate_hz); k < n; ++k) sample(q, Eigen::Vector3d::Zero());
  };
  Eigen::Quaterniond q(Eigen::AngleAxisd(M_PI * n01(rng), RandomAxis(rng)));
  still(q, spec.init_s);
  for (size_t p = 0; p < spec.poses; ++p) {
    const Eigen::Vector3d axis = RandomAxis(rng);
    const double phi = turn(rng);
    const long n = std::lround(spec.motion_s * spec.rate_hz);
    const Eigen::Quaterniond start = q;
    for (long k = 1; k < n; ++k) {
      const double s = static_cast<double>(k) / static_cast<double>(n);
      const double angle = phi * (1 - std::cos(M_PI * s)) / 2;
      const Eigen::Vector3d rate = axis * (phi * M_PI / (2 * spec.motion_s) * std::sin(M_PI * s));
      sample(start * Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis)), rate);
    }
    q = start * Eigen::Quaterniond(Eigen::AngleAxisd(phi, axis));
    still(q, spec.still_s);
  }
  Dataset d;
  d.path = where;
  d.has_gravity = d.has_rate = d.has_time = true;
  d.time = t;
  const size_t n = t.size();
  for (size_t i = 0; i < n; ++i) d.station.push_back(std::to_string(i + 1)), d.line.push_back(static_cast<uint32_t>(i + 2));
  std::vector<double> per_sample;
  per_sample.reserve(n * truth.size());
  for (size_t i = 0; i < n; ++i) per_sample.insert(per_sample.end(), truth.begin(), truth.end());
  InvertTriad(model, per_sample, INCAL_TRIAD_GRAVITY, g, spec.raw_per_unit_g, where, &d.raw_g);
  InvertTriad(model, per_sample, INCAL_TRIAD_RATE, w, spec.raw_per_unit_w, where, &d.raw_w);
  return d;
}

std::string TumbleCsv(const Dataset& d) {
  std::string out = "t,gx,gy,gz,wx,wy,wz\n";
  char buf[160];
  for (size_t s = 0; s < d.size(); ++s) {
    const double* g = &d.raw_g[3 * s];
    const double* w = &d.raw_w[3 * s];
    std::snprintf(buf, sizeof buf, "%.10g,%.15g,%.15g,%.15g,%.15g,%.15g,%.15g\n", d.time[s], g[0], g[1], g[2], w[0], w[1],
                  w[2]);
    out += buf;
  }
  return out;
}

}  // namespace incal
