#include <gtest/gtest.h>

#include "base/errors.h"
#include "geometry/axes.h"

namespace incal {
namespace {

TEST(AxisMap, XReferencePresetIsMinusYXZ) {
  const AxisMap m = AxisMap::FromPreset("x-reference", "dataset.axes");
  const double raw[3] = {1, 2, 3};
  double tool[3];
  m.Apply(raw, tool);
  EXPECT_EQ(tool[0], -2);
  EXPECT_EQ(tool[1], 1);
  EXPECT_EQ(tool[2], 3);
  EXPECT_EQ(m.Entries(), (std::vector<std::string>{"-y", "x", "z"}));
}

TEST(AxisMap, UpHoleZFlipsTwoAxes) {
  const AxisMap m = AxisMap::FromEntries({"x", "-y", "-z"}, "dataset.axes");
  const double raw[3] = {1, 2, 3};
  double tool[3];
  m.Apply(raw, tool);
  EXPECT_EQ(tool[1], -2);
  EXPECT_EQ(tool[2], -3);
}

TEST(AxisMap, RejectsReflectionsAndMalformedEntries) {
  EXPECT_THROW(AxisMap::FromEntries({"x", "y", "-z"}, "k"), ConfigError);
  EXPECT_THROW(AxisMap::FromEntries({"y", "x", "z"}, "k"), ConfigError);  // odd permutation
  EXPECT_THROW(AxisMap::FromEntries({"x", "x", "z"}, "k"), ConfigError);
  EXPECT_THROW(AxisMap::FromEntries({"x", "w", "z"}, "k"), ConfigError);
  EXPECT_THROW(AxisMap::FromEntries({"x", "y"}, "k"), ConfigError);
  EXPECT_THROW(AxisMap::FromPreset("iscwsb", "k"), ConfigError);
  try {
    AxisMap::FromEntries({"x", "y", "-z"}, "fit.yaml: dataset.axes");
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("dataset.axes"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("determinant"), std::string::npos);
  }
}

}  // namespace
}  // namespace incal
