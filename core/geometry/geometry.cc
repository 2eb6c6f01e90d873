#include "geometry/geometry.h"

#include <cmath>

#include <Eigen/Geometry>

namespace incal {
namespace {
// Below this sin(inc) toolface and azimuth are undefined (docs/conventions.md).
constexpr double kVerticalSin = 1e-9;
}  // namespace

Eigen::Vector3d ForwardGravity(const StandAngles& a, const ReferenceField& f) {
  const double si = std::sin(Deg2Rad(a.inc_deg)), ci = std::cos(Deg2Rad(a.inc_deg));
  const double st = std::sin(Deg2Rad(a.tf_deg)), ct = std::cos(Deg2Rad(a.tf_deg));
  return {-f.gravity * si * st, -f.gravity * si * ct, f.gravity * ci};
}

Eigen::Vector3d ForwardMagnetic(const StandAngles& a, const ReferenceField& f) {
  const double si = std::sin(Deg2Rad(a.inc_deg)), ci = std::cos(Deg2Rad(a.inc_deg));
  const double st = std::sin(Deg2Rad(a.tf_deg)), ct = std::cos(Deg2Rad(a.tf_deg));
  const double magnetic_azi = a.azi_deg - f.declination_deg;  // stand azimuths are true when D != 0
  const double sa = std::sin(Deg2Rad(magnetic_azi)), ca = std::cos(Deg2Rad(magnetic_azi));
  const double sd = std::sin(Deg2Rad(f.dip_deg)), cd = std::cos(Deg2Rad(f.dip_deg));
  const double B = f.field_nT;
  return {B * (cd * (ci * ca * st + sa * ct) - sd * si * st),
          B * (cd * (ci * ca * ct - sa * st) - sd * si * ct), B * (cd * si * ca + sd * ci)};
}

StandDirections Directions(const StandAngles& a, double declination_deg) {
  const double si = std::sin(Deg2Rad(a.inc_deg)), ci = std::cos(Deg2Rad(a.inc_deg));
  const double st = std::sin(Deg2Rad(a.tf_deg)), ct = std::cos(Deg2Rad(a.tf_deg));
  const double magnetic_azi = a.azi_deg - declination_deg;
  const double sa = std::sin(Deg2Rad(magnetic_azi)), ca = std::cos(Deg2Rad(magnetic_azi));
  return {Eigen::Vector3d(-si * st, -si * ct, ci),
          Eigen::Vector3d(ci * ca * st + sa * ct, ci * ca * ct - sa * st, si * ca)};
}

DipTrig::DipTrig(double dip_deg) : s(std::sin(Deg2Rad(dip_deg))), c(std::cos(Deg2Rad(dip_deg))) {}

ComputedAngles InverseAngles(const Eigen::Vector3d& g) {
  ComputedAngles out;
  const double gxy = std::hypot(g.x(), g.y());
  out.g_total = g.norm();
  out.inc_deg = Rad2Deg(std::atan2(gxy, g.z()));
  if (out.g_total > 0 && gxy / out.g_total >= kVerticalSin)
    out.tf_deg = WrapDegrees360(Rad2Deg(std::atan2(-g.x(), -g.y())));
  return out;
}

FieldValues FieldOf(const Eigen::Vector3d& g, const Eigen::Vector3d& b) {
  FieldValues f;
  f.g_total = g.norm();
  f.b_total = b.norm();
  if (f.g_total > 0 && f.b_total > 0) f.dip_deg = Rad2Deg(std::atan2(g.dot(b), g.cross(b).norm()));
  return f;
}

ComputedAngles InverseAngles(const Eigen::Vector3d& g, const Eigen::Vector3d& b) {
  ComputedAngles out = InverseAngles(g);
  const FieldValues f = FieldOf(g, b);
  out.b_total = f.b_total;
  out.dip_deg = f.dip_deg;
  const double G = out.g_total;
  if (out.tf_deg) {
    const double y = G * (g.x() * b.y() - g.y() * b.x());
    const double x = b.z() * (g.x() * g.x() + g.y() * g.y()) - g.z() * (g.x() * b.x() + g.y() * b.y());
    out.azi_deg = WrapDegrees360(Rad2Deg(std::atan2(y, x)));
  }
  return out;
}

// Both wraps go through WrapDegrees360, whose result is exactly in [0, 360):
// a tiny negative input would otherwise round to 360 after `+= 360` (and so
// to +180 below), and -0 would print as "-0".
double WrapDegrees180(double deg) {
  const double w = WrapDegrees360(deg + 180.0) - 180.0;
  return w + 0.0;
}

double WrapDegrees360(double deg) {
  double w = std::fmod(deg, 360.0);
  if (w < 0) w += 360.0;
  if (w >= 360.0) w = 0.0;
  return w + 0.0;  // -0 -> +0
}

}  // namespace incal
