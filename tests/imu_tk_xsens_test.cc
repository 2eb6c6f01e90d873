// The real-data check: incal's static-interval fit side by side with imu_tk
// on imu_tk's own Xsens recording (data/imu_tk_xsens/README.md).
#include <string>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "fit/fit.h"
#include "test_support.h"

namespace incal {
namespace {

// imu_tk's figures on its own recording (data/imu_tk_xsens/README.md).
struct ImuTk {
  double scale[3], bias[3], interval_rms;
  size_t intervals;
};

ImuTk ReadImuTk() {
  const YAML::Node j = YAML::LoadFile(std::string(INCAL_SOURCE_DIR) + "/data/imu_tk_xsens/imu_tk_results.json");
  ImuTk t;
  const YAML::Node a = j["accelerometer"];
  for (int k = 0; k < 3; ++k) {
    t.scale[k] = a["scale_m_s2_per_count"][k].as<double>();
    t.bias[k] = a["bias_counts"][k].as<double>();
  }
  t.interval_rms = a["selected"]["interval_mean_magnitude_error_rms_m_s2"].as<double>();
  t.intervals = j["static_intervals"]["selected_intervals"].as<size_t>();
  return t;
}

// incal's accelerometer in imu_tk's convention a = T K (raw - b) with T
// upper-triangular and unit-diagonal (docs/invariant.md): the metric
// S = M^T M of incal's M = L diag(K) has the Cholesky factor U = T K'.
void ToImuTkConvention(const FitResult& r, double scale[3], double bias[3]) {
  auto value = [&](const std::string& name) {
    for (const auto& c : r.coefficients)
      if (c.name == name) return c.value;
    ADD_FAILURE() << name;
    return 0.0;
  };
  const Eigen::Vector3d K(value("K_Gx"), value("K_Gy"), value("K_Gz"));
  const Eigen::Vector3d B(value("B_Gx"), value("B_Gy"), value("B_Gz"));
  Eigen::Matrix3d L;
  L << 1, 0, 0, value("Qg3"), 1, 0, value("Qg2"), value("Qg1"), 1;
  const Eigen::Matrix3d M = L * K.asDiagonal();
  const Eigen::Matrix3d U = Eigen::LLT<Eigen::Matrix3d>(M.transpose() * M).matrixU();
  for (int k = 0; k < 3; ++k) {
    scale[k] = U(k, k);
    bias[k] = -B[k] / K[k];  // u = K r + B = K (r - b)
  }
}

TEST(ImuTkXsens, SideBySideWithImuTkOnItsOwnRecording) {
  const FitConfig fc = LoadFitConfig(std::string(INCAL_SOURCE_DIR) + "/configs/imu_tk_xsens.yaml");
  const FitResult r = Fit(fc, test::BuildPlugins());
  ASSERT_EQ(r.status, FitStatus::kConverged) << r.status_message;
  const ImuTk imu = ReadImuTk();
  ASSERT_TRUE(r.static_detection);
  const StaticDetection& d = *r.static_detection;
  // The detector over imu_tk's initial 50 s gives imu_tk's variance (18.93
  // counts^2), and at imu_tk's chosen multiplier (6) its 38 intervals.
  EXPECT_NEAR(d.noise_floor, 18.93, 0.01);
  bool at_six = false;
  for (const auto& c : d.candidates)
    if (c.multiplier == 6) {
      at_six = true;
      EXPECT_EQ(c.intervals, imu.intervals);
    }
  EXPECT_TRUE(at_six);
  // Its own choice (lowest cost per degree of freedom) lies in imu_tk's range over the multipliers.
  EXPECT_GE(d.intervals.size(), 38u);
  EXPECT_LE(d.intervals.size(), 42u);
  // |G| - g over the interval means: no worse than imu_tk's.
  EXPECT_LE(r.evaluation.residual_rms_gravity, imu.interval_rms);
  double scale[3], bias[3];
  ToImuTkConvention(r, scale, bias);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(scale[k] / imu.scale[k], 1.0, 1e-3) << "axis " << k;
    EXPECT_NEAR(bias[k], imu.bias[k], 1.0) << "axis " << k;  // counts; the range is 26922-40115
  }
  EXPECT_EQ(r.prepared.unused.size(), 12u);  // the magnetometer and the alignment are not fitted
}

}  // namespace
}  // namespace incal
