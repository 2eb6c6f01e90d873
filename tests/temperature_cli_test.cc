// Temperature terms through the incal executable: simulate, fit, apply.
#include <filesystem>
#include <regex>

#include <gtest/gtest.h>

#include "base/errors.h"
#include "test_support.h"

namespace incal {
namespace {

// Temperature terms end to end: simulate hot/cold tumbles, fit with
// temperature terms, and apply reproduces the fit's corrected vectors.
TEST(TemperatureCli, SimulateFitApply) {
  test::TempDir dir("temperature");
  test::WriteFile(dir / "sim.yaml",
                  "output: {dir: data}\nseed: 9\nreference: {gravity: 1.0, field_nT: 50000.0, dip_deg: 60.0}\n"
                  "model: {plugin: linear21}\ntemperature: {values_c: [0, 40, 80], order: 1, reference_c: 25}\n");
  test::WriteFile(dir / "fit.yaml",
                  "dataset: {path: data/stand.csv}\nreference: {gravity: 1.0, field_nT: 50000.0, dip_deg: 60.0}\n"
                  "model: {plugin: linear21, temperature: {order: 1, reference_c: 25}}\noutput: {dir: out}\n");
  ASSERT_EQ(test::RunIncal("simulate sim.yaml", dir.path().string()).exit_code, 0);
  const test::CommandResult f = test::RunIncal("fit fit.yaml --quiet", dir.path().string());
  ASSERT_EQ(f.exit_code, 0) << f.output;
  const std::string coeffs = test::ReadFile(dir / "out/coefficients.yaml");
  EXPECT_NE(coeffs.find("K_Gx@T1"), std::string::npos);
  EXPECT_NE(coeffs.find("temperature: {order: 1, reference_c: 25}"), std::string::npos) << coeffs;
  const test::CommandResult a = test::RunIncal(
      "apply --coefficients out/coefficients.yaml --data data/stand.csv --out applied.csv", dir.path().string());
  ASSERT_EQ(a.exit_code, 0) << a.output;
  EXPECT_EQ(test::FitCsvAsApplyCsv(test::ReadFile(dir / "out/stations.csv")), test::ReadFile(dir / "applied.csv"));
  // A dataset without the temp column cannot be applied to.
  std::string no_temp = test::ReadFile(dir / "data/stand.csv");
  no_temp = std::regex_replace(no_temp, std::regex(",temp,"), ",tmp,");
  test::WriteFile(dir / "no-temp.csv", no_temp);
  const test::CommandResult bad = test::RunIncal(
      "apply --coefficients out/coefficients.yaml --data no-temp.csv --out x.csv", dir.path().string());
  EXPECT_EQ(bad.exit_code, kExitData) << bad.output;
  EXPECT_NE(bad.output.find("missing column 'temp'"), std::string::npos) << bad.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.csv"));
}

}  // namespace
}  // namespace incal
