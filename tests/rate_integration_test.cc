// Gyroscope groundwork (issue 27): the rate integrator's order on a motion
// with a closed-form attitude, Earth's rate on a stand and the gyro-compass
// azimuth against worked examples, and imu_tk's own calibration of its
// Xsens recording giving imu_tk's cost under this integrator.
#include <cmath>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "fit/fit.h"
#include "geometry/earth_rate.h"
#include "geometry/rate_integration.h"
#include "test_support.h"

namespace incal {
namespace {

// q(t) = Rz(a t) Rx(b(t)), b(t) = beta sin(nu t): the body rate is
// (b', a sin b, a cos b) (q' = q (x) (0, w) / 2 with w = Rx(b)^T a e_z + b' e_x).
struct Coning {
  double a = 1.3, beta = 0.7, nu = 2.1;
  Eigen::Quaterniond Attitude(double t) const {
    return Eigen::Quaterniond(Eigen::AngleAxisd(a * t, Eigen::Vector3d::UnitZ())) *
           Eigen::Quaterniond(Eigen::AngleAxisd(beta * std::sin(nu * t), Eigen::Vector3d::UnitX()));
  }
  Eigen::Vector3d Rate(double t) const {
    const double b = beta * std::sin(nu * t);
    return {beta * nu * std::cos(nu * t), a * std::sin(b), a * std::cos(b)};
  }
};

// Angle (rad) between the integrated and the true attitude after T seconds
// in n steps (mean_midpoint: each step's midpoint rate the mean of its ends).
double IntegrationError(const Coning& m, double T, size_t n, bool jitter, bool mean_midpoint = false) {
  std::vector<double> t(n + 1), w(3 * (n + 1));
  for (size_t i = 0; i <= n; ++i) {
    // Jittered sample times (+-20% of a step, as the Xsens recording has), the ends fixed.
    const double j = jitter && i > 0 && i < n ? 0.2 * std::sin(7.3 * i) : 0.0;
    t[i] = T * (i + j) / n;
    Eigen::Map<Eigen::Vector3d> wi(&w[3 * i]);
    wi = m.Rate(t[i]);
  }
  Eigen::Quaterniond q = IntegrateRates(t.data(), w.data(), 0, n);
  if (mean_midpoint) {
    q = Eigen::Quaterniond::Identity();
    for (size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d w0(&w[3 * i]), w1(&w[3 * i + 3]);
      q = RateStep(q, w0, 0.5 * (w0 + w1), w1, t[i + 1] - t[i]);
    }
  }
  return q.angularDistance(m.Attitude(T));
}

TEST(RateIntegration, IsFourthOrderOnAMotionWithAClosedFormAttitude) {
  const Coning m;
  for (bool jitter : {false, true}) {
    const double e1 = IntegrationError(m, 2.0, 100, jitter), e2 = IntegrationError(m, 2.0, 200, jitter);
    // Halving the step: 2^4 = 16 times smaller for 4th order (2nd order would give 4).
    EXPECT_GT(e1 / e2, 12.0) << "jitter " << jitter << ": " << e1 << " " << e2;
    EXPECT_LT(e1 / e2, 20.0) << "jitter " << jitter << ": " << e1 << " " << e2;
    EXPECT_LT(e2, 1e-8);
  }
  // The mean of the two samples as the midpoint rate (imu_tk's) is 2nd order: 4 times smaller.
  const double m1 = IntegrationError(m, 2.0, 100, false, true), m2 = IntegrationError(m, 2.0, 200, false, true);
  EXPECT_GT(m1 / m2, 3.5);
  EXPECT_LT(m1 / m2, 4.5);
  EXPECT_GT(m2, 100 * IntegrationError(m, 2.0, 200, false));
}

// The turned vector's derivative by every sample's rate against central
// differences, on a jittered coning motion (and on a motion of 3 samples,
// where the midpoint is the mean).
TEST(RateIntegration, TheTurnedVectorsJacobianMatchesCentralDifferences) {
  const Coning m;
  for (size_t n : {2, 40}) {
    std::vector<double> t(n + 1), w(3 * (n + 1));
    for (size_t i = 0; i <= n; ++i) {
      t[i] = 0.8 * (i + (i > 0 && i < n ? 0.2 * std::sin(7.3 * i) : 0.0)) / n;
      Eigen::Map<Eigen::Vector3d> wi(&w[3 * i]);
      wi = m.Rate(t[i]);
    }
    const Eigen::Vector3d v0(0.3, -0.5, 0.81);
    std::vector<double> jac;
    const Eigen::Vector3d out = TurnedVector(t.data(), w.data(), 0, n, v0, &jac);
    EXPECT_NEAR((out - IntegrateRates(t.data(), w.data(), 0, n).conjugate() * v0).norm(), 0.0, 1e-15);
    ASSERT_EQ(jac.size(), 9 * (n + 1));
    double worst = 0;
    for (size_t s = 0; s <= n; ++s)
      for (int c = 0; c < 3; ++c) {
        const double h = 1e-6;
        std::vector<double> up = w, down = w;
        up[3 * s + c] += h, down[3 * s + c] -= h;
        const Eigen::Vector3d d = (TurnedVector(t.data(), up.data(), 0, n, v0) -
                                   TurnedVector(t.data(), down.data(), 0, n, v0)) / (2 * h);
        for (int r = 0; r < 3; ++r) worst = std::max(worst, std::fabs(d[r] - jac[9 * s + 3 * r + c]));
      }
    // Central differences of step 1e-6 on O(1) functions: truncation ~1e-12, rounding ~1e-10.
    EXPECT_LT(worst, 1e-8) << n << " steps";
  }
}

TEST(RateIntegration, AConstantRateTurnsByRateTimesTime) {
  const Eigen::Vector3d w(0.3, -0.2, 0.9);
  std::vector<double> t, ws;
  for (int i = 0; i <= 50; ++i) {
    t.push_back(0.01 * i);
    ws.insert(ws.end(), {w.x(), w.y(), w.z()});
  }
  const Eigen::Quaterniond q = IntegrateRates(t.data(), ws.data(), 0, 50);
  const Eigen::Quaterniond exact(Eigen::AngleAxisd(w.norm() * 0.5, w.normalized()));
  EXPECT_LT(q.angularDistance(exact), 1e-11);  // 50 steps x (h|w|/2)^5 / 5! = 1.3e-12
  // A vector fixed in space, seen from the turned tool: turned the other way.
  const Eigen::Vector3d v0(0, 0, 1), v1 = q.conjugate() * v0;
  EXPECT_NEAR((v1 - exact.inverse() * v0).norm(), 0.0, 1e-12);
}

TEST(EarthRate, WorkedExamplesOnAStand) {
  const double lat = 52.0, W = kEarthRateRadPerS;
  // Vertical tool (z down): the rate's down component is -W sin(lat) (it points up in the north).
  Eigen::Vector3d w = EarthRateInToolFrame({0, 0, 0}, lat);
  EXPECT_NEAR(w.z(), -W * std::sin(lat * M_PI / 180), 1e-18);
  EXPECT_NEAR(w.norm(), W, 1e-18);
  // Horizontal, pointing north: the tool axis sees W cos(lat).
  w = EarthRateInToolFrame({90, 0, 0}, lat);
  EXPECT_NEAR(w.z(), W * std::cos(lat * M_PI / 180), 1e-18);
  // Horizontal, pointing east: nothing along the tool axis.
  EXPECT_NEAR(EarthRateInToolFrame({90, 0, 90}, lat).z(), 0.0, 1e-18);
  // |w| = W everywhere; the gyro-compass azimuth gives the stand's back.
  ReferenceField f;
  for (double inc = 10; inc < 175; inc += 20)
    for (double tf = 0; tf < 360; tf += 45)
      for (double azi = 5; azi < 360; azi += 40) {
        const StandAngles a{inc, tf, azi};
        const Eigen::Vector3d r = EarthRateInToolFrame(a, lat);
        EXPECT_NEAR(r.norm(), W, 1e-18);
        const auto az = GyroCompassAzimuth(ForwardGravity(a, f), r);
        ASSERT_TRUE(az);
        EXPECT_NEAR(WrapDegrees180(*az - azi), 0.0, 1e-9) << inc << " " << tf << " " << azi;
      }
  // At a pole there is no horizontal rate, and no azimuth.
  EXPECT_FALSE(GyroCompassAzimuth(ForwardGravity({90, 0, 30}, f), EarthRateInToolFrame({90, 0, 30}, 90.0)));
}

std::vector<std::vector<double>> ReadColumns(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::stringstream s(line);
    std::vector<double> r;
    for (std::string f; std::getline(s, f, ',');) r.push_back(std::stod(f));
    rows.push_back(r);
  }
  return rows;
}

Eigen::Matrix3d RowMajor(const YAML::Node& n) {
  Eigen::Matrix3d m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = n[i][j].as<double>();
  return m;
}

// imu_tk's Xsens recording with imu_tk's own results on it: the still
// intervals at imu_tk's threshold (38), each interval's gravity direction
// (the mean of its central 100 samples, corrected by imu_tk's accelerometer
// calibration), the raw gyroscope samples and imu_tk's gyroscope model
// w = T K (raw - b), b the mean over the first 50 s.
struct ImuTkRecording {
  YAML::Node results;
  std::vector<StaticInterval> intervals;
  std::vector<double> t;
  std::vector<Eigen::Vector3d> raw;  // gyroscope counts
  std::vector<Eigen::Vector3d> down;
  Eigen::Matrix3d T;                 // imu_tk's gyroscope misalignment
  Eigen::Vector3d K, b;

  ImuTkRecording() {
    const std::string dir = std::string(INCAL_SOURCE_DIR) + "/data/imu_tk_xsens/";
    results = YAML::LoadFile(dir + "imu_tk_results.json");
    const FitConfig fc = LoadFitConfig(std::string(INCAL_SOURCE_DIR) + "/configs/imu_tk_xsens.yaml",
                                       {"dataset.static.multipliers=[6]"});
    const FitResult fit = Fit(fc, test::BuildPlugins());
    intervals = fit.static_detection->intervals;
    const auto acc = ReadColumns(dir + "xsens_acc.csv"), gyro = ReadColumns(dir + "xsens_gyro.csv");
    const YAML::Node a = results["accelerometer"], g = results["gyroscope"];
    const Eigen::Matrix3d Ta = RowMajor(a["T_matrix_row_major"]);
    T = RowMajor(g["T_matrix_row_major"]);
    Eigen::Vector3d Ka, ba;
    for (int k = 0; k < 3; ++k) {
      Ka[k] = a["scale_m_s2_per_count"][k].as<double>(), ba[k] = a["bias_counts"][k].as<double>();
      K[k] = g["scale_rad_s_per_count"][k].as<double>();
      b[k] = g["bias_counts_from_initial_static_interval"][k].as<double>();
    }
    for (const auto& row : gyro) t.push_back(row[0]), raw.emplace_back(row[1], row[2], row[3]);
    for (const StaticInterval& s : intervals) {
      const size_t first = (s.first + s.last) / 2 - 50;
      Eigen::Vector3d m = Eigen::Vector3d::Zero();
      for (size_t i = first; i < first + 100; ++i)
        m += Ta * Ka.asDiagonal() * (Eigen::Vector3d(acc[i][1], acc[i][2], acc[i][3]) - ba);
      down.push_back(m.normalized());
    }
  }
  std::vector<double> Rates(const Eigen::Matrix3d& t_matrix, const Eigen::Vector3d& scale) const {
    std::vector<double> w(3 * raw.size());
    for (size_t i = 0; i < raw.size(); ++i) {
      Eigen::Map<Eigen::Vector3d> wi(&w[3 * i]);
      wi = t_matrix * scale.asDiagonal() * (raw[i] - b);
    }
    return w;
  }
};

// imu_tk's gyroscope residual (Tedaldi et al. 2014), with imu_tk's own
// calibration of both triads: over each motion, from the last sample of one
// still interval to the first of the next, the integrated corrected rate
// must turn the first interval's gravity direction onto the next one's.
// imu_tk reports cost 1/2 sum |r|^2 = 1.506956e-3 over these 37 motions:
// this integrator, given imu_tk's numbers, must give it back.
TEST(RateIntegration, ImuTksCalibrationGivesImuTksCostOnItsRecording) {
  const ImuTkRecording rec;
  ASSERT_EQ(rec.intervals.size(), rec.results["static_intervals"]["selected_intervals"].as<size_t>());
  const std::vector<double> w = rec.Rates(rec.T, rec.K);
  const std::vector<double>& t = rec.t;
  double cost = 0, cost_mean_midpoint = 0, centre_to_centre = 0;
  for (size_t k = 0; k + 1 < rec.intervals.size(); ++k) {
    const StaticInterval &from = rec.intervals[k], &to = rec.intervals[k + 1];
    const Eigen::Quaterniond q = IntegrateRates(t.data(), w.data(), from.last, to.first);
    cost += 0.5 * (rec.down[k + 1] - q.conjugate() * rec.down[k]).squaredNorm();
    Eigen::Quaterniond mean_midpoint = Eigen::Quaterniond::Identity();  // imu_tk's step
    for (size_t i = from.last; i < to.first; ++i) {
      const Eigen::Vector3d w0(&w[3 * i]), w1(&w[3 * i + 3]);
      mean_midpoint = RateStep(mean_midpoint, w0, 0.5 * (w0 + w1), w1, t[i + 1] - t[i]);
    }
    cost_mean_midpoint += 0.5 * (rec.down[k + 1] - mean_midpoint.conjugate() * rec.down[k]).squaredNorm();
    // Integrated from centre to centre instead, the still time's residual
    // bias turns gravity too.
    const Eigen::Quaterniond whole =
        IntegrateRates(t.data(), w.data(), (from.first + from.last) / 2, (to.first + to.last) / 2);
    centre_to_centre += 0.5 * (rec.down[k + 1] - whole.conjugate() * rec.down[k]).squaredNorm();
  }
  const double imu_tk = rec.results["gyroscope"]["final_cost"].as<double>();
  std::printf("imu_tk's calibration under this integrator: cost %.7g (imu_tk %.7g; with the mean as the midpoint "
              "rate %.7g); centre to centre %.4g\n", cost, imu_tk, cost_mean_midpoint, centre_to_centre);
  // Both midpoint rules (imu_tk's mean of the two samples, and the cubic)
  // give imu_tk's cost within 4e-4 of itself, and differ by 1e-4 from each
  // other at 100 Hz: the rest is not the midpoint rule (not traced further;
  // imu_tk's parameters are read at the 10 digits it printed).
  EXPECT_NEAR(cost_mean_midpoint / imu_tk, 1.0, 1e-3);
  EXPECT_NEAR(cost / imu_tk, 1.0, 1e-3);
  EXPECT_GT(centre_to_centre, 3 * imu_tk);
}

// imu_tk's gyroscope model fitted with this residual and its analytic
// Jacobian (TurnedVector's, chained with dw/d(scale, misalignment)), by
// Gauss-Newton from imu_tk's own start (scale 1/6258 count per rad/s, no
// misalignment, the bias of the first 50 s): the cost is no worse than
// imu_tk's and the scales within 0.5% of its. A first use of the pieces the
// rate triad's objective will be made of (issue 27), not yet the triad.
TEST(RateIntegration, ImuTksGyroscopeModelFittedWithThisResidualMatchesImuTk) {
  const ImuTkRecording rec;
  // theta: K (3), then mis_yz, mis_zy, mis_zx, mis_xz, mis_xy, mis_yx (imu_tk's names):
  // T = [[1, -mis_yz, mis_zy], [mis_xz, 1, -mis_zx], [-mis_xy, mis_yx, 1]].
  auto matrix = [](const Eigen::Matrix<double, 9, 1>& th) {
    Eigen::Matrix3d T;
    T << 1, -th[3], th[4], th[6], 1, -th[5], -th[7], th[8], 1;
    return T;
  };
  // dT/d theta_{3+k}: the entry and sign each misalignment sits at.
  const int row[6] = {0, 0, 1, 1, 2, 2}, col[6] = {1, 2, 2, 0, 0, 1};
  const double sign[6] = {-1, 1, -1, 1, -1, 1};
  Eigen::Matrix<double, 9, 1> th = Eigen::Matrix<double, 9, 1>::Zero();
  th.head<3>().setConstant(rec.results["imu_tk_settings_in_test_imu_calib"]["init_gyro_scale"][0].as<double>());
  const size_t motions = rec.intervals.size() - 1;
  double cost = 0;
  for (int iteration = 0; iteration < 20; ++iteration) {
    const Eigen::Matrix3d T = matrix(th);
    const std::vector<double> w = rec.Rates(T, th.head<3>());
    Eigen::VectorXd r(3 * motions);
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(3 * motions, 9);
    for (size_t k = 0; k < motions; ++k) {
      const size_t first = rec.intervals[k].last, last = rec.intervals[k + 1].first;
      std::vector<double> dv;
      const Eigen::Vector3d v = TurnedVector(rec.t.data(), w.data(), first, last, rec.down[k], &dv);
      r.segment<3>(3 * k) = rec.down[k + 1] - v;
      for (size_t s = first; s <= last; ++s) {
        const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> dvdw(&dv[9 * (s - first)]);
        const Eigen::Vector3d u = rec.raw[s] - rec.b;  // w = T K u
        Eigen::Matrix<double, 3, 9> dwdth = Eigen::Matrix<double, 3, 9>::Zero();
        for (int j = 0; j < 3; ++j) dwdth.col(j) = T.col(j) * u[j];
        for (int m = 0; m < 6; ++m) dwdth(row[m], 3 + m) = sign[m] * th[col[m]] * u[col[m]];
        J.middleRows<3>(3 * k) -= dvdw * dwdth;
      }
    }
    cost = 0.5 * r.squaredNorm();
    const Eigen::Matrix<double, 9, 1> step = (J.transpose() * J).ldlt().solve(-J.transpose() * r);
    th += step;
    if (step.norm() < 1e-12 * th.norm()) break;
  }
  const YAML::Node g = rec.results["gyroscope"];
  const double imu_tk = g["final_cost"].as<double>();
  std::printf("fitted: cost %.7g (imu_tk %.7g); scale/imu_tk's %.5f %.5f %.5f; mis_zx %.5f (imu_tk %.5f)\n", cost,
              imu_tk, th[0] / g["scale_rad_s_per_count"][0].as<double>(),
              th[1] / g["scale_rad_s_per_count"][1].as<double>(), th[2] / g["scale_rad_s_per_count"][2].as<double>(),
              th[5], g["mis_zx"].as<double>());
  EXPECT_LE(cost, imu_tk * (1 + 1e-3));  // no worse (the integrators' cost agrees to 4e-4: above)
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(th[k] / g["scale_rad_s_per_count"][k].as<double>(), 1.0, 0.005) << k;
}

}  // namespace
}  // namespace incal
