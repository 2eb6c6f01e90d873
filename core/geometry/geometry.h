// Frames and angles (docs/conventions.md): earth frame NEV (magnetic North,
// East, Vertical down), tool frame with Z down-hole, passive rotation
// C = Rz(tf - 90) Ry(inc) Rz(azi_magnetic).
#ifndef INCAL_GEOMETRY_H_
#define INCAL_GEOMETRY_H_

#include <optional>

#include <Eigen/Core>

namespace incal {

// The reference field of a stand: total gravity (corrected unit), total
// magnetic field (nT) and dip (degrees, positive below the horizon).
struct ReferenceField {
  double gravity = 1.0;
  double field_nT = 50000.0;
  double dip_deg = 60.0;
  // East of true north, degrees. With D != 0 every azimuth incal reads or
  // writes (stand azimuths, computed azimuths) is a true azimuth:
  // true = magnetic + D. The field is always modelled in the magnetic frame.
  double declination_deg = 0.0;
  // Which of the three a config gave (NaN stands for the others). A fit
  // needs only those its triads and objective use: gravity with an
  // accelerometer, field_nT with a magnetometer, dip_deg with a
  // magnetometer on the reference objective or both triads on the
  // invariant one (CheckReferenceField, fit.cc).
  bool has_gravity = true, has_field = true, has_dip = true;
};

struct StandAngles {
  double inc_deg = 0.0;
  double tf_deg = 0.0;
  double azi_deg = 0.0;
};

// Theoretical sensor vectors for a tool at the given angles (azi_deg a true
// azimuth when the field has a declination).
Eigen::Vector3d ForwardGravity(const StandAngles& a, const ReferenceField& f);
Eigen::Vector3d ForwardMagnetic(const StandAngles& a, const ReferenceField& f);

// The same for loops over stations, with three sincos per station: the
// unit vectors along gravity (`down`) and towards magnetic north in the
// horizontal plane (`north`), in tool axes. Gravity is G * down and the
// field B * (cos(dip) * north + sin(dip) * down).
struct StandDirections {
  Eigen::Vector3d down, north;
};
StandDirections Directions(const StandAngles& a, double declination_deg);
// sin and cos of the field's dip, once per loop.
struct DipTrig {
  explicit DipTrig(double dip_deg);
  double s, c;
};
inline Eigen::Vector3d ForwardField(const StandDirections& t, const DipTrig& dip, double field) {
  return field * (dip.c * t.north + dip.s * t.down);
}

// Angles computed from sensor vectors. Toolface and azimuth are empty where
// sin(inc) < 1e-9 (undefined at vertical); azimuth is empty without B.
struct ComputedAngles {
  double inc_deg = 0.0;
  std::optional<double> tf_deg;
  std::optional<double> azi_deg;
  double g_total = 0.0;
  double b_total = 0.0;
  std::optional<double> dip_deg;
};
// |g|, |b| and the dip angle between them (what field QC needs), exactly as
// InverseAngles computes them, without its angles.
struct FieldValues {
  double g_total = 0.0, b_total = 0.0;
  std::optional<double> dip_deg;
};
FieldValues FieldOf(const Eigen::Vector3d& g, const Eigen::Vector3d& b);

ComputedAngles InverseAngles(const Eigen::Vector3d& g);
ComputedAngles InverseAngles(const Eigen::Vector3d& g, const Eigen::Vector3d& b);

// wrap(x) into [-180, 180): 180 maps to -180, never +180; never -0.
double WrapDegrees180(double deg);
// wrap(x) into [0, 360); never -0 or 360.
double WrapDegrees360(double deg);

constexpr double kPi = 3.14159265358979323846;
inline double Deg2Rad(double d) { return d * kPi / 180.0; }
inline double Rad2Deg(double r) { return r * 180.0 / kPi; }

}  // namespace incal

#endif  // INCAL_GEOMETRY_H_
