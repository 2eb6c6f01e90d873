// linear21 specifics: the analytic Jacobian against the Jet one, the
// skew-symmetric misalignment, and the exact rotation's size at 1 degree.
#include <cmath>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "base/errors.h"
#include "jobs/simulate.h"
#include "plugin_host/model.h"
#include "test_support.h"

namespace incal {
namespace {

Model Linear21(const OptionList& options) {
  return Model(test::BuildPlugins().Find(INCAL_PLUGIN_MODEL, "linear21"), options, "test");
}

TEST(Linear21, CoefficientNamesAndOrderAsSpecified) {
  Model m = Linear21({});
  const std::vector<std::string> expected = {"K_Gx", "K_Gy", "K_Gz", "B_Gx", "B_Gy", "B_Gz", "K_Bx",
                                             "K_By", "K_Bz", "B_Bx", "B_By", "B_Bz", "Qg1",  "Qg2",
                                             "Qg3",  "Qb1",  "Qb2",  "Qb3",  "Qr4",  "Qr5",  "Qr6"};
  EXPECT_EQ(m.parameter_names(), expected);
  EXPECT_EQ(std::string(GroupName(m.group(18))), "alignment");
}

TEST(Linear21, AnalyticJacobianMatchesJets) {
  SimulationConfig sc = test::StandConfig("linear21", {}, 5);
  const Simulation sim = Simulate(sc, test::BuildPlugins());
  Model analytic = Linear21({}), jet = Linear21({{"jacobian", "jet"}});
  test::ExpectSameEvaluation(analytic, jet, sim.truth, sim.data, 1e-15 * 2, 1e-15 * 1e5);
}

// Corrected field of one unit raw vector along each axis, with only the
// given misalignment angles set.
Eigen::Matrix3d MisalignmentMatrix(const OptionList& options, double q4, double q5, double q6) {
  Model m = Linear21(options);
  std::vector<double> p = m.Nominal(1.0, 1.0);
  p[18] = q4, p[19] = q5, p[20] = q6;
  Eigen::Matrix3d R;
  for (int c = 0; c < 3; ++c) {
    double raw_b[3] = {0, 0, 0}, raw_g[3] = {0, 0, 1}, g[3], f[3];
    raw_b[c] = 1;
    incal_model_eval q{1, p.data(), 0, raw_g, raw_b, g, f, nullptr, nullptr, nullptr, nullptr, nullptr};
    m.Evaluate(q);
    for (int r = 0; r < 3; ++r) R(r, c) = f[r];
  }
  return R;
}

TEST(Linear21, MisalignmentIsSkewSymmetricSmallRotation) {
  const Eigen::Matrix3d R = MisalignmentMatrix({}, 1e-3, 2e-3, -3e-3);
  const Eigen::Matrix3d S = R - Eigen::Matrix3d::Identity();
  EXPECT_NEAR((S + S.transpose()).norm(), 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(S(0, 1), 1e-3);   // +q4
  EXPECT_DOUBLE_EQ(S(1, 0), -1e-3);  // -q4
  EXPECT_DOUBLE_EQ(S(0, 2), -2e-3);  // -q5
  EXPECT_DOUBLE_EQ(S(1, 2), -3e-3);  // +q6
}

TEST(Linear21, ExactRotationIsOrthonormalAndDiffersAtOneDegreeAsDocumented) {
  const double a = 1.0 * M_PI / 180.0;
  const Eigen::Matrix3d R = MisalignmentMatrix({{"rotation", "exact"}}, a, 0, 0);
  EXPECT_NEAR((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-14);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
  const Eigen::Matrix3d small = MisalignmentMatrix({}, a, 0, 0);
  // docs/models.md: at 1 degree the small-angle form is off by ~1.5e-4 relative (a^2 / 2).
  EXPECT_NEAR((R - small).cwiseAbs().maxCoeff(), a * a / 2, 1e-6);
}

TEST(Linear21, RejectsBadOptionValues) {
  try {
    Linear21({{"rotation", "exactly"}});
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("rotation: expected one of small-angle, exact; got 'exactly'"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace incal
