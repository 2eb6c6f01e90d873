// Conventions (docs/conventions.md): test vectors, round trips, vertical.
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "geometry/geometry.h"
#include "geometry/statistics.h"

namespace incal {
namespace {

struct Vector {
  double inc, tf, az, gx, gy, gz, bx, by, bz;
};

// The table of docs/conventions.md (G = 1, B = 50000 nT, dip 60), printed to 6 and 3 decimals.
const Vector kVectors[] = {
    {0, 0, 0, 0, 0, 1, 0, 25000.000, 43301.270},
    {90, 0, 0, 0, -1, 0, 0, -43301.270, 25000.000},
    {90, 90, 90, -1, 0, 0, -43301.270, -25000.000, 0},
    {45, 30, 60, -0.353553, -0.612372, 0.707107, 7860.106, -29687.166, 39457.457},
    {30, 210, 300, 0.250000, 0.433013, 0.866025, 24162.659, -1450.318, 43750.000},
    {120, -45, 180, 0.612372, -0.612372, -0.500000, 17677.670, -17677.670, -43301.270},
};

ReferenceField Field() { return {1.0, 50000.0, 60.0, 0.0}; }

TEST(ForwardModel, MatchesPublishedTestVectors) {
  for (const auto& v : kVectors) {
    SCOPED_TRACE(testing::Message() << "inc " << v.inc << " tf " << v.tf << " az " << v.az);
    const Eigen::Vector3d g = ForwardGravity({v.inc, v.tf, v.az}, Field());
    const Eigen::Vector3d b = ForwardMagnetic({v.inc, v.tf, v.az}, Field());
    EXPECT_NEAR(g.x(), v.gx, 5e-7);
    EXPECT_NEAR(g.y(), v.gy, 5e-7);
    EXPECT_NEAR(g.z(), v.gz, 5e-7);
    EXPECT_NEAR(b.x(), v.bx, 5e-4);
    EXPECT_NEAR(b.y(), v.by, 5e-4);
    EXPECT_NEAR(b.z(), v.bz, 5e-4);
  }
}

TEST(InverseAngles, RecoversTestVectorAngles) {
  for (const auto& v : kVectors) {
    if (v.inc == 0) continue;
    SCOPED_TRACE(testing::Message() << "inc " << v.inc << " tf " << v.tf << " az " << v.az);
    const ComputedAngles a = InverseAngles({v.gx, v.gy, v.gz}, {v.bx, v.by, v.bz});
    EXPECT_NEAR(a.inc_deg, v.inc, 1e-4);
    ASSERT_TRUE(a.tf_deg && a.azi_deg);
    EXPECT_NEAR(WrapDegrees180(*a.tf_deg - v.tf), 0.0, 1e-4);
    EXPECT_NEAR(WrapDegrees180(*a.azi_deg - v.az), 0.0, 1e-4);
    EXPECT_NEAR(*a.dip_deg, 60.0, 1e-4);
  }
}

TEST(InverseAngles, VerticalHasUndefinedToolfaceAndAzimuth) {
  const ComputedAngles a = InverseAngles({0, 0, 1}, {0, 25000.0, 43301.270});
  EXPECT_EQ(a.inc_deg, 0.0);
  EXPECT_FALSE(a.tf_deg.has_value());
  EXPECT_FALSE(a.azi_deg.has_value());
  const ComputedAngles up = InverseAngles({0, 0, -1}, {0, 25000.0, -43301.270});
  EXPECT_EQ(up.inc_deg, 180.0);
  EXPECT_FALSE(up.tf_deg.has_value());
  EXPECT_FALSE(up.azi_deg.has_value());
}

TEST(InverseAngles, PublishedAccelerometerExample) {
  // G = (0.383, 0.321, 0.866) g: |G| = 0.9998 g, I = 29.987 deg.
  const ComputedAngles a = InverseAngles(Eigen::Vector3d(0.383, 0.321, 0.866));
  EXPECT_NEAR(a.g_total, 0.9998, 5e-5);
  EXPECT_NEAR(a.inc_deg, 29.987, 5e-4);
}

TEST(InverseAngles, RoundTripOverRandomAngles) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < 2000; ++i) {
    const StandAngles s{1.0 + 178.0 * u(rng), 360.0 * u(rng), 360.0 * u(rng)};
    const ReferenceField f{9.80665, 48000.0 + 4000 * u(rng), -80 + 160 * u(rng), 0};
    const ComputedAngles a = InverseAngles(ForwardGravity(s, f), ForwardMagnetic(s, f));
    ASSERT_NEAR(a.inc_deg, s.inc_deg, 1e-9);
    ASSERT_NEAR(WrapDegrees180(*a.tf_deg - s.tf_deg), 0, 1e-8);
    ASSERT_NEAR(WrapDegrees180(*a.azi_deg - s.azi_deg), 0, 1e-8);
    ASSERT_NEAR(*a.dip_deg, f.dip_deg, 1e-9);
    ASSERT_NEAR(a.g_total, f.gravity, 1e-12);
    ASSERT_NEAR(a.b_total, f.field_nT, 1e-8);
  }
}

TEST(WrapDegrees, IntoHalfOpenIntervals) {
  EXPECT_EQ(WrapDegrees180(180.0), -180.0);
  EXPECT_EQ(WrapDegrees180(-180.0), -180.0);
  EXPECT_DOUBLE_EQ(WrapDegrees180(359.0), -1.0);
  EXPECT_DOUBLE_EQ(WrapDegrees180(-721.0), -1.0);
  EXPECT_EQ(WrapDegrees360(360.0), 0.0);
  EXPECT_DOUBLE_EQ(WrapDegrees360(-45.0), 315.0);
}

TEST(WrapDegrees, NeverPlus180Or360OrMinusZeroByRounding) {
  // A tiny negative angle would round to 360 after "+= 360", i.e. +180 as
  // an error; -0 would print as "-0".
  for (double tiny : {-1e-14, -1e-20, -0.0}) {
    EXPECT_LT(WrapDegrees360(tiny), 360.0) << tiny;
    EXPECT_FALSE(std::signbit(WrapDegrees360(tiny))) << tiny;
    EXPECT_LT(WrapDegrees180(tiny - 180.0), 180.0) << tiny;
    EXPECT_GE(WrapDegrees180(tiny - 180.0), -180.0) << tiny;
    EXPECT_FALSE(std::signbit(WrapDegrees180(-0.0)));
  }
  EXPECT_EQ(WrapDegrees360(-1e-20), 0.0);
  EXPECT_EQ(WrapDegrees180(180.0 - 1e-20), -180.0);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", WrapDegrees360(-0.0));
  EXPECT_STREQ(buf, "0");
  std::snprintf(buf, sizeof buf, "%.9g", WrapDegrees180(-0.0));
  EXPECT_STREQ(buf, "0");
}

TEST(Declination, StandAzimuthsAreTrueAzimuths) {
  // With declination D the field is the same physical field, so a tool at
  // true azimuth A + D sees what it sees at magnetic azimuth A with D = 0.
  ReferenceField magnetic = Field(), with_d = Field();
  with_d.declination_deg = 7.5;
  const StandAngles a{45.0, 30.0, 60.0}, a_true{45.0, 30.0, 67.5};
  EXPECT_LT((ForwardMagnetic(a_true, with_d) - ForwardMagnetic(a, magnetic)).norm(), 1e-9);
}

TEST(AngleErrors, NearVerticalStationsExcludedFromToolfaceStatistics) {
  const StandAngles stand{3.0, 10.0, 20.0};
  const ComputedAngles c = InverseAngles(ForwardGravity(stand, Field()), ForwardMagnetic(stand, Field()));
  const StationErrors e = AngleErrors(c, stand, 5.0);
  // Defined, so reported per station; left out of the statistics only.
  ASSERT_TRUE(e.d_tf.has_value());
  ASSERT_TRUE(e.d_azi.has_value());
  EXPECT_NEAR(*e.d_tf, 0.0, 1e-9);
  EXPECT_TRUE(e.excluded);
  const AngleErrorStats s = SummariseErrors({e, AngleErrors(c, {3.0, 10.0, 20.0}, 1.0)}, true);
  EXPECT_EQ(s.inc.n, 2u);
  EXPECT_EQ(s.tf.n, 1u);
  EXPECT_EQ(s.tf.excluded, 1u);
}

TEST(Summarise, MeanStdRmsMax) {
  const SummaryStats s = Summarise({1.0, -1.0, 3.0, std::nullopt});
  EXPECT_EQ(s.n, 3u);
  EXPECT_EQ(s.excluded, 1u);
  EXPECT_DOUBLE_EQ(s.mean, 1.0);
  EXPECT_DOUBLE_EQ(s.std, 2.0);                 // sample std about the mean
  EXPECT_DOUBLE_EQ(s.rms, std::sqrt(11.0 / 3));  // founding paper's sigma
  EXPECT_DOUBLE_EQ(s.max_abs, 3.0);
}

}  // namespace
}  // namespace incal
