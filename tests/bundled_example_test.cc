// The bundled example (data/example): made by the committed simulate
// config, fitted by the committed fit config.
#include <cmath>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "test_support.h"

namespace incal {
namespace {

// The bundled example is what `incal simulate configs/simulate.yaml` makes.
TEST(BundledExample, IsReproducedByTheCommittedSimulateConfig) {
  test::TempDir dir("example");
  const test::CommandResult r =
      test::RunIncal("simulate '" INCAL_SOURCE_DIR "/configs/simulate.yaml' --out '" + dir.path().string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(test::ReadFile(dir / "stand.csv"), test::ReadFile(INCAL_SOURCE_DIR "/data/example/stand.csv"));
  EXPECT_EQ(test::ReadFile(dir / "truth.yaml"), test::ReadFile(INCAL_SOURCE_DIR "/data/example/truth.yaml"));
}

// The example config fits the bundled example, and the fitted coefficients
// agree with its truth within 4 sigma.
TEST(BundledExample, FitRecoversTruth) {
  test::TempDir dir("example-fit");
  const test::CommandResult r =
      test::RunIncal("fit '" INCAL_SOURCE_DIR "/configs/fit.yaml' --quiet --out '" + dir.path().string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const YAML::Node truth = YAML::LoadFile(INCAL_SOURCE_DIR "/data/example/truth.yaml")["parameters"];
  const YAML::Node fitted = YAML::LoadFile(dir / "coefficients.yaml")["parameters"];
  ASSERT_EQ(fitted.size(), 21u);
  for (const auto& p : fitted) {
    const std::string name = p["name"].as<std::string>();
    EXPECT_LT(std::fabs(p["value"].as<double>() - truth[name].as<double>()), 4 * p["sigma"].as<double>()) << name;
  }
}

}  // namespace
}  // namespace incal
