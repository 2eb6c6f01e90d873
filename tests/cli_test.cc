// The incal executable end to end. The reader error cases are in the
// bad-input catalogue (bad_input_catalogue_test.cc).
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "base/errors.h"
#include "test_support.h"

namespace incal {
namespace {

const char* kSimConfig = R"(output: {dir: data, file: stand.csv}
seed: 5
reference: {gravity: 1.0, field_nT: 50000.0, dip_deg: 60.0}
model: {plugin: linear21}
noise: {gravity: 1.0e-4, magnetic: 20.0}
)";

const char* const kFitConfig = test::kStandFitConfig;

class Cli : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir("cli");
    test::WriteFile(*dir_ / "sim.yaml", kSimConfig);
    const test::CommandResult r = test::RunIncal("simulate sim.yaml", dir_->path().string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    stand_ = test::ReadFile(*dir_ / "data/stand.csv");
  }
  static void TearDownTestSuite() { delete dir_; }

  // A fresh case folder with the stand (possibly edited) and a fit config.
  void SetUp() override {
    case_ = std::make_unique<test::TempDir>("case");
    std::filesystem::create_directories(case_->path() / "data");
    test::WriteFile(*case_ / "data/stand.csv", stand_);
    test::WriteFile(*case_ / "fit.yaml", kFitConfig);
  }
  test::CommandResult FitCase(const std::string& extra = "") {
    return test::RunIncal("fit fit.yaml " + extra, case_->path().string());
  }
  // Expects the exit code, each fragment in the output, and no outputs.
  void ExpectFailure(int code, const std::vector<std::string>& fragments, const std::string& extra = "") {
    const test::CommandResult r = FitCase(extra);
    EXPECT_EQ(r.exit_code, code) << r.output;
    for (const auto& f : fragments) EXPECT_NE(r.output.find(f), std::string::npos) << "missing '" << f << "' in:\n" << r.output;
    EXPECT_FALSE(std::filesystem::exists(case_->path() / "out")) << "outputs appeared after a failed run";
  }
  static std::string ReplaceLine(const std::string& text, size_t line_no, const std::string& line) {
    std::stringstream in(text);
    std::string out, l;
    for (size_t i = 1; std::getline(in, l); ++i) out += (i == line_no ? line : l) + "\n";
    return out;
  }
  void WriteStand(const std::string& text) { test::WriteFile(*case_ / "data/stand.csv", text); }
  void WriteConfig(const std::string& text) { test::WriteFile(*case_ / "fit.yaml", text); }

  static test::TempDir* dir_;
  static std::string stand_;
  std::unique_ptr<test::TempDir> case_;
};
test::TempDir* Cli::dir_ = nullptr;
std::string Cli::stand_;

// A status message longer than a line (an outlier's, with its remedy) is
// printed whole, and the lines after it too: a 256-byte buffer cut both.
TEST_F(Cli, TheSummaryPrintsALongStatusMessageWholeAndTheLinesAfterIt) {
  std::stringstream in(stand_);
  std::string line;
  for (int i = 0; i < 10; ++i) std::getline(in, line);  // the header, then S0001...S0009
  std::vector<std::string> f;
  for (size_t a = 0, c;; a = c + 1) {
    c = line.find(',', a);
    f.push_back(line.substr(a, c == std::string::npos ? std::string::npos : c - a));
    if (c == std::string::npos) break;
  }
  f[6] = std::to_string(0.5 * std::stod(f[6]));  // gz halved: S0009 far off its gravity reference
  std::string edited;
  for (size_t i = 0; i < f.size(); ++i) edited += (i ? "," : "") + f[i];
  WriteStand(ReplaceLine(stand_, 10, edited));
  const test::CommandResult r = FitCase();
  EXPECT_EQ(r.exit_code, kExitNotConverged) << r.output;
  const size_t status = r.output.find("status: failed (");
  ASSERT_NE(status, std::string::npos) << r.output;
  const std::string status_line = r.output.substr(status, r.output.find('\n', status) - status);
  EXPECT_GT(status_line.size(), 255u);
  // The message ends with what the solver said, after the remedy.
  EXPECT_NE(status_line.find("robust loss"), std::string::npos) << status_line;
  EXPECT_NE(status_line.find(". Fit: converged"), std::string::npos) << status_line;
  EXPECT_EQ(status_line.back(), ')') << status_line;
  EXPECT_NE(r.output.find("\niterations "), std::string::npos) << r.output;
}

TEST_F(Cli, FitWritesOutputsAndApplyReproducesThem) {
  const test::CommandResult r = FitCase();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("before: rms"), std::string::npos);
  for (const char* f : {"coefficients.yaml", "report.json", "stations.csv"})
    EXPECT_TRUE(std::filesystem::exists(case_->path() / "out" / f)) << f;
  const std::string report = test::ReadFile(*case_ / "out/report.json");
  EXPECT_NE(report.find("\"status\": \"converged\""), std::string::npos);
  EXPECT_NE(report.find("\"holdout\": 44"), std::string::npos) << report;

  const test::CommandResult a =
      test::RunIncal("apply --coefficients out/coefficients.yaml --data data/stand.csv --out applied.csv",
                     case_->path().string());
  ASSERT_EQ(a.exit_code, 0) << a.output;
  // Same corrected vectors as the fit's own stations.csv, column by column
  // (apply has no split column and none of the fit-only columns).
  const std::string fit_csv = test::ReadFile(*case_ / "out/stations.csv");
  const std::string app_csv = test::ReadFile(*case_ / "applied.csv");
  EXPECT_EQ(test::FitCsvAsApplyCsv(fit_csv), app_csv);
}

TEST_F(Cli, SetOverridesAConfigKey) {
  const test::CommandResult r = FitCase("--set solver.options.max_iterations=1");
  EXPECT_EQ(r.exit_code, kExitNotConverged) << r.output;
  EXPECT_NE(test::ReadFile(*case_ / "out/report.json").find("\"status\": \"not_converged\""), std::string::npos);
}

TEST_F(Cli, EverySolverFitsTheSameStand) {
  for (const char* solver : {"ceres-lm", "ipopt"}) {
    const test::CommandResult r = FitCase(std::string("--quiet --set solver.plugin=") + solver + " --out out-" + solver);
    EXPECT_EQ(r.exit_code, 0) << solver << ": " << r.output;
    EXPECT_NE(test::ReadFile(*case_ / ("out-" + std::string(solver) + "/report.json")).find("\"solver\": \"" + std::string(solver) + "\""),
              std::string::npos);
  }
}

TEST_F(Cli, HelpAndUnknownCommand) {
  EXPECT_EQ(test::RunIncal("help").exit_code, 0);
  EXPECT_EQ(test::RunIncal("fit --help").exit_code, 0);
  const test::CommandResult r = test::RunIncal("fits");
  EXPECT_EQ(r.exit_code, kExitUsage);
  EXPECT_NE(r.output.find("unknown command"), std::string::npos);
}

}  // namespace
}  // namespace incal

namespace incal {
namespace {

// Column `name` of every data row of a CSV.
std::vector<std::string> Column(const std::string& csv, const std::string& name) {
  std::stringstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  for (size_t s = 0, c;; s = c + 1) {
    c = line.find(',', s);
    header.push_back(line.substr(s, c == std::string::npos ? std::string::npos : c - s));
    if (c == std::string::npos) break;
  }
  const size_t k = std::find(header.begin(), header.end(), name) - header.begin();
  std::vector<std::string> out;
  while (std::getline(in, line)) {
    size_t s = 0;
    for (size_t i = 0; i < k; ++i) s = line.find(',', s) + 1;
    out.push_back(line.substr(s, line.find(',', s) - s));
  }
  return out;
}

TEST_F(Cli, NearVerticalStationsKeepTheirToolfaceErrorsAndAreFlagged) {
  // With min_inclination_deg 20 the stations at 15 and 165 degrees leave
  // the RB/AZIM statistics, but their errors are defined and written.
  ASSERT_EQ(FitCase("--set evaluation.min_inclination_deg=20").exit_code, 0);
  const std::string csv = test::ReadFile(*case_ / "out/stations.csv");
  const auto inc = Column(csv, "inc_ref"), d_tf = Column(csv, "d_tf"), flag = Column(csv, "tf_azi_excluded");
  const auto before = Column(csv, "d_tf_before"), res_g = Column(csv, "res_g");
  size_t excluded = 0;
  for (size_t s = 0; s < inc.size(); ++s) {
    const bool near = std::stod(inc[s]) < 20 || std::stod(inc[s]) > 160;
    EXPECT_EQ(flag[s], near ? "1" : "0") << s;
    EXPECT_FALSE(d_tf[s].empty()) << "station " << s << " has a defined toolface";
    EXPECT_FALSE(before[s].empty());
    EXPECT_GT(std::stod(res_g[s]), 0.0);
    excluded += near;
  }
  EXPECT_EQ(excluded, 64u);
  const std::string report = test::ReadFile(*case_ / "out/report.json");
  EXPECT_NE(report.find("\"excluded\": " + std::to_string(excluded - excluded / 5)), std::string::npos);
}

TEST_F(Cli, AFailedWriteToStandardOutputIsAnError) {
  const int status = std::system(("cd '" + case_->path().string() + "' && '" INCAL_CLI_PATH
                                  "' fit fit.yaml > /dev/full 2>/dev/null").c_str());
  EXPECT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), kExitOutput);
}

TEST_F(Cli, NoNegativeZeroInOutputs) {
  ASSERT_EQ(FitCase().exit_code, 0);
  const std::string csv = test::ReadFile(*case_ / "out/stations.csv");
  EXPECT_EQ(csv.find(",-0,"), std::string::npos);
  EXPECT_EQ(csv.find(",-0\n"), std::string::npos);
}

TEST_F(Cli, DeclinationMakesStandAndComputedAzimuthsTrue) {
  // The same raw data with every stand azimuth shifted by D and
  // declination D: the same coefficients, computed azimuths shifted by D,
  // the same azimuth errors.
  ASSERT_EQ(FitCase("--out plain").exit_code, 0);
  std::stringstream in(stand_);
  std::string line, shifted;
  std::getline(in, line);
  shifted = line + "\n";
  const auto azi_col = [&] {
    size_t k = 0;
    for (size_t p = 0; p < line.find("azi"); ++p) k += line[p] == ',';
    return k;
  }();
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    for (size_t s = 0, c;; s = c + 1) {
      c = line.find(',', s);
      f.push_back(line.substr(s, c == std::string::npos ? std::string::npos : c - s));
      if (c == std::string::npos) break;
    }
    f[azi_col] = std::to_string(WrapDegrees360(std::stod(f[azi_col]) + 7.5));
    for (size_t i = 0; i < f.size(); ++i) shifted += (i ? "," : "") + f[i];
    shifted += "\n";
  }
  WriteStand(shifted);
  ASSERT_EQ(FitCase("--out true --set reference.declination_deg=7.5").exit_code, 0);
  const YAML::Node a = YAML::LoadFile(*case_ / "plain/coefficients.yaml");
  const YAML::Node b = YAML::LoadFile(*case_ / "true/coefficients.yaml");
  for (size_t i = 0; i < a["parameters"].size(); ++i) {
    const double va = a["parameters"][i]["value"].as<double>(), vb = b["parameters"][i]["value"].as<double>();
    EXPECT_NEAR(va, vb, 1e-6 * (std::fabs(va) + 1e-3) + 1e-9) << a["parameters"][i]["name"].as<std::string>();
  }
  const auto azi_a = Column(test::ReadFile(*case_ / "plain/stations.csv"), "azi");
  const auto azi_b = Column(test::ReadFile(*case_ / "true/stations.csv"), "azi");
  const auto d_a = Column(test::ReadFile(*case_ / "plain/stations.csv"), "d_azi");
  const auto d_b = Column(test::ReadFile(*case_ / "true/stations.csv"), "d_azi");
  for (size_t s = 0; s < azi_a.size(); ++s) {
    EXPECT_NEAR(WrapDegrees180(std::stod(azi_b[s]) - std::stod(azi_a[s]) - 7.5), 0.0, 1e-4) << s;
    EXPECT_NEAR(std::stod(d_a[s]), std::stod(d_b[s]), 1e-4) << s;
  }
}

TEST_F(Cli, ApplyRefusesCoefficientsOfAFitThatDidNotConvergeUnlessForced) {
  ASSERT_EQ(FitCase("--set solver.options.max_iterations=1").exit_code, kExitNotConverged);
  const std::string apply = "apply --coefficients out/coefficients.yaml --data data/stand.csv --out applied.csv";
  const test::CommandResult refused = test::RunIncal(apply, case_->path().string());
  EXPECT_EQ(refused.exit_code, kExitUsage) << refused.output;
  EXPECT_NE(refused.output.find("not_converged"), std::string::npos) << refused.output;
  EXPECT_NE(refused.output.find("--force"), std::string::npos) << refused.output;
  EXPECT_FALSE(std::filesystem::exists(*case_ / "applied.csv"));
  const test::CommandResult forced = test::RunIncal(apply + " --force", case_->path().string());
  EXPECT_EQ(forced.exit_code, 0) << forced.output;
  EXPECT_NE(forced.output.find("warning"), std::string::npos) << forced.output;
  EXPECT_TRUE(std::filesystem::exists(*case_ / "applied.csv"));
}

TEST_F(Cli, InternalErrorsHaveTheirOwnExitCodeAndSayItIsABug) {
  const test::CommandResult r =
      FitCase("--plugin-path '" INCAL_BAD_PLUGIN_DIR "' --set model.plugin=nullname --quiet");
  EXPECT_EQ(r.exit_code, kExitInternal) << r.output;
  EXPECT_NE(r.output.find("internal error"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("bug"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(case_->path() / "out"));
}

TEST_F(Cli, DataAndPathOverridesAreRelativeToTheCurrentDirectory) {
  // Run from the case folder's parent: --data, --out and --set paths are
  // relative to where the command runs, like any command-line path.
  const std::string name = case_->path().filename().string();
  const std::string parent = case_->path().parent_path().string();
  std::filesystem::rename(*case_ / "data/stand.csv", *case_ / "moved.csv");
  test::CommandResult r = test::RunIncal("fit " + name + "/fit.yaml --data " + name + "/moved.csv --out " + name +
                                             "/o1 --quiet", parent);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(*case_ / "o1/report.json"));
  r = test::RunIncal("fit " + name + "/fit.yaml --set dataset.path=" + name + "/moved.csv --set output.dir=" + name +
                         "/o2 --quiet", parent);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(*case_ / "o2/report.json"));
}

TEST_F(Cli, HoldoutNoneSwitchesItOff) {
  ASSERT_EQ(FitCase("--set evaluation.holdout=none").exit_code, 0);
  const std::string report = test::ReadFile(*case_ / "out/report.json");
  EXPECT_NE(report.find("\"holdout\": 0"), std::string::npos) << report.substr(0, 600);
  std::filesystem::remove_all(case_->path() / "out");
  ExpectFailure(kExitUsage, {"evaluation.holdout", "none"}, "--set evaluation.holdout=nothing");
}

TEST_F(Cli, OneSetSwapsTheModelOnTheShippedConfig) {
  const test::CommandResult r = test::RunIncal("fit '" INCAL_SOURCE_DIR "/configs/fit.yaml' --quiet --out out "
                                               "--set model.plugin=full-matrix", case_->path().string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  std::filesystem::remove_all(case_->path() / "out");
  // An option that belongs to another model says how to clear it.
  ExpectFailure(kExitUsage, {"model.options.rotation", "full-matrix", "--set model.options={}"},
                "--set model.options.rotation=exact --set model.plugin=full-matrix");
}

TEST_F(Cli, VersionUnitsAndToolMetadataReachTheOutputs) {
  const test::CommandResult v = test::RunIncal("--version");
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_NE(v.output.find("incal " INCAL_VERSION_FOR_TESTS), std::string::npos) << v.output;
  WriteConfig(std::string(kFitConfig) + "tool: {serial: MWD-0412, type: MWD, operator: A. Driller, stand: lab-3, "
                                        "date: 2026-12-13}\n");
  const test::CommandResult r = FitCase();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("DEV  (inc)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("AZIM (azi)"), std::string::npos);
  EXPECT_NE(r.output.find(" g, magnetic"), std::string::npos) << r.output;
  const YAML::Node c = YAML::LoadFile(*case_ / "out/coefficients.yaml");
  EXPECT_EQ(c["incal_version"].as<std::string>(), INCAL_VERSION_FOR_TESTS);
  EXPECT_EQ(c["tool"]["serial"].as<std::string>(), "MWD-0412");
  EXPECT_EQ(c["parameters"][0]["unit"].as<std::string>(), "g per raw unit");
  EXPECT_EQ(c["parameters"][3]["unit"].as<std::string>(), "g");
  EXPECT_EQ(c["parameters"][9]["unit"].as<std::string>(), "nT");
  EXPECT_EQ(c["parameters"][12]["unit"].as<std::string>(), "rad");
  const YAML::Node j = YAML::LoadFile(*case_ / "out/report.json");  // JSON is YAML
  EXPECT_EQ(j["tool"]["operator"].as<std::string>(), "A. Driller");
  EXPECT_EQ(j["units"]["magnetic"].as<std::string>(), "nT");
  EXPECT_GT(j["coefficients"][0]["value_over_sigma"].as<double>(), 100.0);
  // A dataset that declares another serial is applied with a warning.
  WriteStand("# serial: MWD-0999\n" + stand_);
  const test::CommandResult a = test::RunIncal(
      "apply --coefficients out/coefficients.yaml --data data/stand.csv --out applied.csv", case_->path().string());
  EXPECT_EQ(a.exit_code, 0) << a.output;
  EXPECT_NE(a.output.find("MWD-0999"), std::string::npos) << a.output;
  EXPECT_NE(a.output.find("MWD-0412"), std::string::npos) << a.output;
}

}  // namespace
}  // namespace incal

namespace incal {
namespace {

// A certificate is part of the fit's output set; a tool that fails it exits
// 7 naming the term, a tool that passes exits 0.
TEST_F(Cli, ACertificateIsInTheOutputSetAndAFailedOneExitsSeven) {
  WriteConfig(std::string(kFitConfig) + "certificate: {toolcode: '" INCAL_SOURCE_DIR
                                        "/configs/toolcodes/iscwsa-mwd-rev5.yaml', location: bay 2}\n");
  const test::CommandResult pass = FitCase();
  ASSERT_EQ(pass.exit_code, 0) << pass.output;
  EXPECT_NE(pass.output.find("certificate (ISCWSA MWD rev 5, 44 validation stations): PASS"), std::string::npos)
      << pass.output;
  const std::string json = test::ReadFile(*case_ / "out/certificate.json");
  EXPECT_NE(json.find("\"verdict\": \"pass\""), std::string::npos);
  EXPECT_NE(json.find("\"location\": \"bay 2\""), std::string::npos);
  EXPECT_NE(test::ReadFile(*case_ / "out/incal-manifest.json").find("certificate.json"), std::string::npos);

  // MBX held to a tolerance no tool meets.
  test::WriteFile(*case_ / "tc.yaml", "name: strict\nterms:\n  MBX: {sigma: 70, tolerance: 0.01}\n");
  WriteConfig(std::string(kFitConfig) + "certificate: {toolcode: tc.yaml}\n");
  const test::CommandResult fail = FitCase();
  EXPECT_EQ(fail.exit_code, kExitCertificateFailed) << fail.output;
  EXPECT_NE(fail.output.find("fails its certificate"), std::string::npos) << fail.output;
  EXPECT_NE(fail.output.find("MBX: bound"), std::string::npos) << fail.output;
  EXPECT_NE(test::ReadFile(*case_ / "out/certificate.json").find("\"verdict\": \"fail\""), std::string::npos);
}

}  // namespace
}  // namespace incal
