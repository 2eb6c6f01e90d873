// incal bench through the CLI on a two-scenario suite: the structure of
// bench.json, honest sigmas and the accuracy floor for the truth model, and a
// deliberately biased out-of-tree contestant that the z statistics expose.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "test_support.h"

namespace incal {
namespace {

constexpr const char* kSuite = R"(
tools: 16
quick_tools: 8
seed: 3
holdout_fraction: 0.25
contestants:
  - {name: linear21, model: {plugin: linear21}, solver: {plugin: gauss-newton}}
  - {name: biased, model: {plugin: test-biased-linear21}, solver: {plugin: gauss-newton}}
  - {name: polynomial3, model: {plugin: polynomial, options: {order: 3}}, solver: {plugin: gauss-newton}}
scenarios:
  - name: linear-stand
    description: linear21 truth on the full grid, sensor noise only
    contestants: [linear21, biased]
    simulate:
      seed: 11
      reference: {gravity: 1.0, field_nT: 50000.0, dip_deg: 60.0}
      model: {plugin: linear21}
      noise: {gravity: 1.0e-4, magnetic: 20.0, stand_deg: 0.0}
  - name: cubic-sensors
    description: cubic truth; linear21 cannot reach the floor
    contestants: [linear21, polynomial3]
    simulate:
      seed: 12
      reference: {gravity: 1.0, field_nT: 50000.0, dip_deg: 60.0}
      model: {plugin: polynomial, options: {order: 3}}
      truth: {draw: {nonlinear_ppm: 300}}
      schedule: {kind: random, count: 300}
      noise: {gravity: 1.0e-4, magnetic: 20.0, stand_deg: 0.0}
)";

const YAML::Node* Cell(const YAML::Node& cells, const std::string& scenario, const std::string& contestant,
                       YAML::Node* out) {
  for (size_t i = 0; i < cells.size(); ++i)
    if (cells[i]["scenario"].as<std::string>() == scenario && cells[i]["contestant"].as<std::string>() == contestant) {
      out->reset(cells[i]);
      return out;
    }
  return nullptr;
}

TEST(Bench, QuickSuiteScoresHonestSigmasTheFloorAndABiasedContestant) {
  test::TempDir dir("bench");
  test::WriteFile(dir / "suite.yaml", kSuite);
  const test::CommandResult r = test::RunIncal("bench suite.yaml --quick --jobs 2 --out out --plugin-path '" +
                                               std::string(INCAL_TEST_PLUGIN_DIR) + "'", dir.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const YAML::Node j = YAML::LoadFile(dir / "out/bench.json");
  for (const char* key : {"machine", "date", "commit", "command", "quick", "tools", "scenarios", "cells"})
    EXPECT_TRUE(j[key]) << key;
  EXPECT_TRUE(j["quick"].as<bool>());
  EXPECT_EQ(j["tools"].as<int>(), 8);
  EXPECT_NE(j["command"].as<std::string>().find("--quick"), std::string::npos);
  ASSERT_EQ(j["cells"].size(), 4u);

  YAML::Node c;
  // linear21 on its own scenario: sigmas honest, accuracy at the floor.
  ASSERT_TRUE(Cell(j["cells"], "linear-stand", "linear21", &c));
  EXPECT_EQ(c["converged"].as<int>(), 8);
  EXPECT_TRUE(c["sigmas"]["comparable"].as<bool>());
  EXPECT_EQ(c["sigmas"]["count"].as<int>(), 8 * 21);
  const double z_std = c["sigmas"]["z_std"].as<double>();
  EXPECT_GE(z_std, 0.8);
  EXPECT_LE(z_std, 1.25);
  for (const char* a : {"inc", "tf", "azi"}) EXPECT_LE(c["accuracy"]["ratio_to_truth_model"][a].as<double>(), 1.1) << a;
  EXPECT_GT(c["efficiency"].as<double>(), 0.5);
  EXPECT_GT(c["speed"]["fits_per_s"].as<double>(), 0);
  for (const char* key : {"holdout_rms_deg", "ratio_to_truth_model"}) EXPECT_TRUE(c["accuracy"][key]) << key;

  // The biased plugin (K_Gx applied 1% too large) has the truth's coefficient
  // names, so it is compared with the truth, and its z statistics give it away.
  ASSERT_TRUE(Cell(j["cells"], "linear-stand", "biased", &c));
  EXPECT_TRUE(c["sigmas"]["comparable"].as<bool>());
  EXPECT_GT(std::fabs(c["sigmas"]["z_mean"].as<double>()), 3.0) << c["sigmas"];

  // A linear model on cubic sensors is far from the floor; the truth's own model is at it.
  ASSERT_TRUE(Cell(j["cells"], "cubic-sensors", "linear21", &c));
  EXPECT_FALSE(c["sigmas"]["comparable"].as<bool>());
  EXPECT_GT(c["accuracy"]["ratio_to_truth_model"]["inc"].as<double>(), 1.3);
  ASSERT_TRUE(Cell(j["cells"], "cubic-sensors", "polynomial3", &c));
  EXPECT_LE(c["accuracy"]["ratio_to_truth_model"]["inc"].as<double>(), 1.1);

  const std::string md = test::ReadFile(dir / "out/bench.md");
  EXPECT_NE(md.find("## linear-stand"), std::string::npos);
  EXPECT_NE(md.find("| contestant | converged | DEV ratio"), std::string::npos);
  const std::string html = test::ReadFile(dir / "out/bench.html");
  EXPECT_NE(html.find("<svg"), std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);
}

// The shipped suite's mis-set-stations scenario at its full 20 tools: the
// robust contestant's sigmas are honest (z std within 0.9-1.1; over 420 z
// values the std's own standard error is about 0.035), and, being the same
// fit as the floor, its efficiency is about 1. The plain sigma formula read
// 0.36 and 12.9 here.
TEST(Bench, ShippedSuiteRobustSigmasAreHonestOnMisSetStations) {
  test::TempDir dir("bench-shipped");
  const test::CommandResult r =
      test::RunIncal("bench '" + std::string(INCAL_SOURCE_DIR) + "/benchmarks/suite.yaml' --jobs 2 --quiet --out out",
                     dir.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const YAML::Node j = YAML::LoadFile(dir / "out/bench.json");
  YAML::Node c;
  ASSERT_TRUE(Cell(j["cells"], "mis-set-stations", "linear21+cauchy/gauss-newton", &c));
  EXPECT_EQ(c["converged"].as<int>(), 20);
  ASSERT_TRUE(c["sigmas"]["comparable"].as<bool>());
  EXPECT_EQ(c["sigmas"]["count"].as<int>(), 20 * 21);
  const double z_std = c["sigmas"]["z_std"].as<double>();
  EXPECT_GE(z_std, 0.9);
  EXPECT_LE(z_std, 1.1);
  EXPECT_GT(c["efficiency"].as<double>(), 0.8);
  EXPECT_LT(c["efficiency"].as<double>(), 1.25);
}

TEST(Bench, ABadContestantIsAConfigErrorNamingIt) {
  test::TempDir dir("bench-bad");
  std::string suite = kSuite;
  const std::string from = "solver: {plugin: gauss-newton}}";
  suite.replace(suite.find(from), from.size(), "solver: {plugin: gauss-newton, options: {max_iteratons: 3}}}");
  test::WriteFile(dir / "suite.yaml", suite);
  const test::CommandResult r = test::RunIncal("bench suite.yaml --quick --out out", dir.path().string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("contestant linear21"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("max_iteratons"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));

  // An unknown truth model is caught before anything runs too.
  suite = kSuite;
  const std::string truth = "model: {plugin: polynomial, options: {order: 3}}\n      truth";
  suite.replace(suite.find(truth), truth.size(), "model: {plugin: polynomal}\n      truth");
  test::WriteFile(dir / "suite.yaml", suite);
  const test::CommandResult t = test::RunIncal(
      "bench suite.yaml --quick --out out --plugin-path '" + std::string(INCAL_TEST_PLUGIN_DIR) + "'", dir.path().string());
  EXPECT_EQ(t.exit_code, 2) << t.output;
  EXPECT_NE(t.output.find("simulate.model.plugin"), std::string::npos) << t.output;
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

}  // namespace
}  // namespace incal
