// imu_tk and ArduPilot: other programs' affine forms of the correction.
#include "export/peer_exports.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "base/errors.h"
#include "export/affine_form.h"
#include "fit/station_results.h"

namespace incal {

namespace {

std::string Number(double v, const char* format = "%.17g") {
  char buf[48];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

double MaxAbs(const Eigen::Matrix3d& m) { return m.cwiseAbs().maxCoeff(); }

// imu_tk prints Eigen matrices: rows of numbers separated by spaces.
std::string Rows(const Eigen::MatrixXd& m) {
  std::string s;
  for (int i = 0; i < m.rows(); ++i) {
    for (int j = 0; j < m.cols(); ++j) s += (j ? " " : "") + Number(m(i, j));
    s += "\n";
  }
  return s;
}

// The corrected gravity unit in m/s^2 per unit, from the fit's reference.
double MetresPerSecondSquaredPerUnit(const ExportSource& s) {
  const double g = s.coefficients.reference.gravity;
  if (std::abs(g - 1.0) < 0.2) return 9.80665;
  if (std::abs(g - 9.80665) < 0.5) return 1.0;
  throw ConfigError(s.coefficients_path + ": reference.gravity: " + Number(g, "%g") +
                    " is neither 1 (g) nor about 9.81 (m/s^2); ArduPilot's accelerometer parameters are in m/s^2, "
                    "and the unit of this fit's gravity is not known");
}

struct ArduPilotParams {
  Eigen::Vector3d mag_offsets = Eigen::Vector3d::Zero();  // raw units, added to the raw reading
  Eigen::Matrix3d mag_matrix = Eigen::Matrix3d::Identity();  // symmetric, nT -> milligauss folded in
  Eigen::Vector3d acc_offsets = Eigen::Vector3d::Zero();  // raw units, subtracted
  Eigen::Vector3d acc_scales = Eigen::Vector3d::Ones();   // to m/s^2
};

// Each value as a .param file holds it (float32), so that the error stated
// is the written file's.
double AsWritten(double v) { return std::strtod(Number(v, "%.9g").c_str(), nullptr); }

ArduPilotParams Rounded(ArduPilotParams p) {
  for (int i = 0; i < 3; ++i) {
    p.mag_offsets[i] = AsWritten(p.mag_offsets[i]);
    p.acc_offsets[i] = AsWritten(p.acc_offsets[i]);
    p.acc_scales[i] = AsWritten(p.acc_scales[i]);
    for (int j = 0; j < 3; ++j) p.mag_matrix(i, j) = AsWritten(p.mag_matrix(std::min(i, j), std::max(i, j)));
  }
  return p;
}

// Least squares over the stations: F/100 = S r + t (S symmetric), ofs = S^-1 t.
void FitMagnetometer(const ExportSource& s, ArduPilotParams* p) {
  Eigen::Matrix<double, 9, 9> N = Eigen::Matrix<double, 9, 9>::Zero();
  Eigen::Matrix<double, 9, 1> rhs = Eigen::Matrix<double, 9, 1>::Zero();
  static const int kSym[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};  // S's 6 unknowns
  for (const ExportStation& st : s.stations)
    for (int i = 0; i < 3; ++i) {
      Eigen::Matrix<double, 9, 1> row = Eigen::Matrix<double, 9, 1>::Zero();
      for (int j = 0; j < 3; ++j) row[kSym[i][j]] += st.raw_b[j];
      row[6 + i] = 1;
      N += row * row.transpose();
      rhs += row * (st.b[i] / 100.0);
    }
  const Eigen::Matrix<double, 9, 1> x = N.ldlt().solve(rhs);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) p->mag_matrix(i, j) = x[kSym[i][j]];
  p->mag_offsets = p->mag_matrix.inverse() * x.tail<3>();
}

// Per axis: u G_i = s r_i + t, offset o = -t / s.
void FitAccelerometer(const ExportSource& s, double unit, ArduPilotParams* p) {
  for (int i = 0; i < 3; ++i) {
    Eigen::Matrix2d N = Eigen::Matrix2d::Zero();
    Eigen::Vector2d rhs = Eigen::Vector2d::Zero();
    for (const ExportStation& st : s.stations) {
      const Eigen::Vector2d row(st.raw_g[i], 1.0);
      N += row * row.transpose();
      rhs += row * (unit * st.g[i]);
    }
    const Eigen::Vector2d x = N.ldlt().solve(rhs);
    p->acc_scales[i] = x[0];
    p->acc_offsets[i] = -x[1] / x[0];
  }
}

ApproximationError Measure(const ExportSource& s, const ArduPilotParams& p, double unit) {
  ApproximationError e;
  e.stations = s.stations.size();
  for (const ExportStation& st : s.stations) {
    Eigen::Vector3d g = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero();
    if (s.gravity) {
      const Eigen::Vector3d r(st.raw_g[0], st.raw_g[1], st.raw_g[2]);
      g = p.acc_scales.cwiseProduct(r - p.acc_offsets) / unit;
      e.gravity = std::max(e.gravity, std::abs(g.norm() - st.g.norm()));
    }
    if (s.magnetic) {
      b = 100.0 * p.mag_matrix * (Eigen::Vector3d(st.raw_b[0], st.raw_b[1], st.raw_b[2]) + p.mag_offsets);
      e.field_nT = std::max(e.field_nT, std::abs(b.norm() - st.b.norm()));
    }
    if (!s.gravity) continue;
    const ComputedAngles a =
        StationResults::CorrectedAngles(g, b, s.magnetic, s.coefficients.reference.declination_deg);
    e.inc_deg = std::max(e.inc_deg, std::abs(a.inc_deg - st.angles.inc_deg));
    if (st.angles.inc_deg < s.coefficients.min_inclination_deg) continue;
    if (a.tf_deg && st.angles.tf_deg)
      e.tf_deg = std::max(e.tf_deg, std::abs(WrapDegrees180(*a.tf_deg - *st.angles.tf_deg)));
    if (a.azi_deg && st.angles.azi_deg)
      e.azi_deg = std::max(e.azi_deg, std::abs(WrapDegrees180(*a.azi_deg - *st.angles.azi_deg)));
  }
  return e;
}

// Why a triad's correction is not in ArduPilot's form, or "".
std::string NotExpressible(const AffineForm& f, bool magnetic) {
  std::string why = f.not_affine;
  const Eigen::Matrix3d& A = f.A;
  if (magnetic && MaxAbs(A - A.transpose()) > 1e-12 * MaxAbs(A))
    why += std::string(why.empty() ? "" : ", ") + "a matrix that is not symmetric (largest asymmetry " +
           Number(MaxAbs(A - A.transpose()) / MaxAbs(A), "%.2g") + " relative)";
  Eigen::Matrix3d off = A;
  off.diagonal().setZero();
  if (!magnetic && MaxAbs(off) > 1e-12 * MaxAbs(A))
    why += std::string(why.empty() ? "" : ", ") + "cross-axis terms (ArduPilot's accelerometer has per-axis scales only)";
  return why;
}

std::string ParamLine(const std::string& name, double v) { return name + "," + Number(v, "%.9g") + "\n"; }

}  // namespace

std::string ExportImuTk(const ExportSource& s, std::vector<std::string>* notes) {
  if (!s.gravity)
    throw ConfigError(s.coefficients_path + ": imu_tk's form is the accelerometer's, and these coefficients have none");
  const AffineForm f = AffineFormOf(s, INCAL_TRIAD_GRAVITY);
  if (!f.not_affine.empty())
    throw ConfigError(s.coefficients_path + ": model '" + s.coefficients.model_plugin +
                      "' is not expressible in imu_tk's form a = T K (r - b): " + f.not_affine);
  const Eigen::Matrix3d U = (f.A.transpose() * f.A).llt().matrixL().transpose();  // A = Q U
  const Eigen::Vector3d scale = U.diagonal();
  const Eigen::Matrix3d T = U * scale.cwiseInverse().asDiagonal();
  const Eigen::Vector3d bias = -f.A.inverse() * f.c;
  const Eigen::Matrix3d Q = f.A * U.inverse();
  std::string q;
  for (int i = 0; i < 3; ++i) {
    const std::string row = Rows(Q.row(i));
    q += (i ? "; " : "") + row.substr(0, row.size() - 1);  // without its line end
  }
  notes->push_back("imu_tk's frame is incal's corrected frame rotated: G = Q a with Q = [" + q +
                   "] (docs/export.md, \"imu_tk\")");
  // imu_tk's loader reads the 21 numbers and nothing after them: the
  // provenance and the gauge follow them, where they cannot be misread.
  return Rows(T) + "\n" + Rows(Eigen::Matrix3d(scale.asDiagonal())) + "\n" + Rows(bias) + "\n" +
         ProvenanceLines(s, "imu_tk", "# ") + "# " + notes->back() + "\n";
}

std::string ExportArduPilot(const ExportSource& s, bool approximate, ApproximationError* error,
                            std::vector<std::string>* notes) {
  ArduPilotParams p;
  std::string why;
  const double unit = s.gravity ? MetresPerSecondSquaredPerUnit(s) : 1.0;
  if (s.magnetic) {
    const AffineForm f = AffineFormOf(s, INCAL_TRIAD_MAGNETIC);
    const std::string w = NotExpressible(f, true);
    if (!w.empty()) why += "magnetometer: " + w;
    p.mag_matrix = f.A / 100.0;  // nT -> milligauss
    p.mag_offsets = f.A.inverse() * f.c;
    if (!w.empty() && approximate) FitMagnetometer(s, &p);
  }
  if (s.gravity) {
    const AffineForm f = AffineFormOf(s, INCAL_TRIAD_GRAVITY);
    const std::string w = NotExpressible(f, false);
    if (!w.empty()) why += std::string(why.empty() ? "" : "; ") + "accelerometer: " + w;
    p.acc_scales = unit * f.A.diagonal();
    p.acc_offsets = -f.c.cwiseQuotient(f.A.diagonal());
    if (!w.empty() && approximate) FitAccelerometer(s, unit, &p);
  }
  if (!why.empty() && !approximate)
    throw ConfigError(s.coefficients_path + ": model '" + s.coefficients.model_plugin +
                      "' is not expressible in ArduPilot's form (" + why +
                      "); pass --approximate to write the closest such form with the errors it introduces");
  p = Rounded(p);
  std::string out = ProvenanceLines(s, std::string("ardupilot") + (approximate ? " --approximate" : ""), "# ");
  out += "# compass: B_mGauss = DIA/ODI matrix * (raw + COMPASS_OFS); accelerometer: a_m/s2 = INS_ACCSCAL * "
         "(raw - INS_ACCOFFS), per axis (docs/export.md)\n";
  if (!s.stations.empty()) {
    *error = Measure(s, p, unit);
    char buf[400];
    std::snprintf(buf, sizeof buf,
                  "# %s: largest differences from incal over the fit's %zu stations: inc %.3g deg, tf %.3g deg, azi "
                  "%.3g deg, |G| %.3g, |B| %.3g nT\n",
                  why.empty() ? "exact" : "approximate", error->stations, error->inc_deg, error->tf_deg,
                  error->azi_deg, error->gravity, error->field_nT);
    out += buf;
    notes->push_back(buf + 2);
    notes->back().pop_back();
  }
  if (!why.empty()) out += "# not expressible exactly: " + why + "\n";
  if (s.magnetic) {
    const char* axes = "XYZ";
    for (int i = 0; i < 3; ++i) out += ParamLine(std::string("COMPASS_OFS_") + axes[i], p.mag_offsets[i]);
    for (int i = 0; i < 3; ++i) out += ParamLine(std::string("COMPASS_DIA_") + axes[i], p.mag_matrix(i, i));
    out += ParamLine("COMPASS_ODI_X", p.mag_matrix(0, 1)) + ParamLine("COMPASS_ODI_Y", p.mag_matrix(0, 2)) +
           ParamLine("COMPASS_ODI_Z", p.mag_matrix(1, 2)) + ParamLine("COMPASS_SCALE", 1.0);
  }
  if (s.gravity) {
    const char* axes = "XYZ";
    for (int i = 0; i < 3; ++i) out += ParamLine(std::string("INS_ACCOFFS_") + axes[i], p.acc_offsets[i]);
    for (int i = 0; i < 3; ++i) out += ParamLine(std::string("INS_ACCSCAL_") + axes[i], p.acc_scales[i]);
  }
  return out;
}

}  // namespace incal
