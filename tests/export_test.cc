// `incal export` (docs/export.md): each format read back by a reader written
// here from the format's documentation, against incal's own evaluation of
// the fit's stations (`incal apply`).
#include <cmath>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "export/export.h"
#include "jobs/apply.h"
#include "jobs/simulate.h"
#include "outputs/coefficients_file.h"
#include "test_support.h"

namespace incal {
namespace {

const std::string kSource = INCAL_SOURCE_DIR;

// The bundled example fitted once: its coefficients, and incal's own
// corrected stations (Apply) with the raw readings they came from.
struct ExampleFit {
  test::TempDir dir{"export-example"};
  std::string coefficients;
  ApplyResult applied;
};

const ExampleFit& Example() {
  static ExampleFit* f = [] {
    auto* e = new ExampleFit;
    const test::CommandResult r =
        test::RunIncal("fit configs/fit.yaml --out '" + (e->dir.path() / "out").string() + "' --quiet", kSource);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    e->coefficients = (e->dir.path() / "out" / "coefficients.yaml").string();
    e->applied = Apply(e->coefficients, kSource + "/data/example/stand.csv", test::BuildPlugins());
    return e;
  }();
  return *f;
}

// A copy of the example's coefficients, changed by `edit` and written as
// incal writes (its checksum valid), into dir/name.
std::string EditedCoefficients(const test::TempDir& dir, const std::string& name,
                               const std::function<void(CoefficientsFile*)>& edit) {
  CoefficientsFile c = CoefficientsFile::Read(Example().coefficients);
  edit(&c);
  const std::string path = (dir.path() / name).string();
  test::WriteFile(path, c.ToYaml());
  return path;
}

double Relative(const Eigen::Vector3d& got, const Eigen::Vector3d& want) { return (got - want).norm() / want.norm(); }

std::string Compiler(const std::string& name) {
  return std::system(("command -v " + name + " > /dev/null 2>&1").c_str()) == 0 ? name : "";
}

// Exports `coefficients` as C (double and float32), compiles each with gcc
// and clang (-std=c99 -Wall -Wextra -Werror -pedantic) and runs its test
// main: every one of `stations` against incal's corrected vectors and
// angles, 1e-12 relative (1e-9 deg) in double, within the stated error in
// float32.
void CheckCompiledExport(const std::string& coefficients, const std::string& cwd, size_t stations) {
  const std::string clang = Compiler("clang-14").empty() ? Compiler("clang") : Compiler("clang-14");
  ASSERT_FALSE(clang.empty()) << "clang is needed (scripts/install-deps.sh installs clang-14)";
  for (const bool single : {false, true}) {
    test::TempDir dir("export-c");
    const std::string out = (dir.path() / "c").string();
    const test::CommandResult r = test::RunIncal(
        "export '" + coefficients + "' --format c --out '" + out + "'" + (single ? " --float" : ""), cwd);
    ASSERT_EQ(r.exit_code, 0) << r.output;
    if (single) {
      EXPECT_NE(r.output.find("float32: worst difference from incal over " + std::to_string(stations) + " stations"),
                std::string::npos)
          << r.output;
    }
    for (const std::string& cc : {std::string("gcc"), clang}) {
      const std::string exe = (dir.path() / ("t-" + cc)).string();
      const std::string build = "cd '" + out + "' && " + cc +
                                " -std=c99 -Wall -Wextra -Werror -pedantic -o '" + exe +
                                "' incal_calibration.c incal_calibration_test.c -lm > '" + exe + ".log' 2>&1";
      ASSERT_EQ(std::system(build.c_str()), 0) << cc << ": " << test::ReadFile(exe + ".log");
      const std::string run = "'" + exe + "' > '" + exe + ".out' 2>&1";
      const int status = std::system(run.c_str());
      const std::string said = test::ReadFile(exe + ".out");
      EXPECT_EQ(status, 0) << cc << (single ? " float" : " double") << ": " << said;
      EXPECT_NE(said.find(std::to_string(stations) + " vectors"), std::string::npos) << said;
      EXPECT_NE(said.find(": ok"), std::string::npos) << said;
    }
  }
}

TEST(Export, CCompilesWithGccAndClangAndMatchesApplyOnEveryStation) {
  const ExampleFit& e = Example();
  CheckCompiledExport(e.coefficients, kSource, e.applied.stations.g.size());
}

// The other paths of the generated code: polynomial terms, the exact
// rotation, temperature terms (the temperature parameter) and a declination.
TEST(Export, CWithPolynomialExactRotationTemperatureAndDeclination) {
  test::TempDir dir("export-ct");
  const OptionList options = {{"order", "3"}, {"rotation", "exact"}};
  SimulationConfig sc = test::StandConfig("polynomial", options, 31);
  sc.temperature.values_c = {5, 45, 85};
  sc.temperature.order = 1;
  sc.reference.declination_deg = 4.5;
  sc.output_dir = dir.path() / "data";
  WriteSimulation(sc, Simulate(sc, test::BuildPlugins()));
  test::WriteFile((dir.path() / "fit.yaml").string(),
                  "dataset: {path: data/stand.csv}\n"
                  "reference: {gravity: 1.0, field_nT: 50000.0, dip_deg: 60.0, declination_deg: 4.5}\n"
                  "model: {plugin: polynomial, options: {order: 3, rotation: exact}, "
                  "temperature: {order: 1, reference_c: 25.0}}\n"
                  "solver: {plugin: gauss-newton}\noutput: {dir: out}\n");
  const test::CommandResult fit = test::RunIncal("fit fit.yaml --quiet", dir.path().string());
  ASSERT_EQ(fit.exit_code, 0) << fit.output;
  CheckCompiledExport((dir.path() / "out/coefficients.yaml").string(), dir.path().string(), 3 * 224);
}

TEST(Export, PluginsSaysWhichModelsStateTheNormalForm) {
  const test::CommandResult r =
      test::RunIncal("plugins --json --plugin-path '" INCAL_TEST_PLUGIN_DIR "'", kSource);
  const YAML::Node j = YAML::Load(r.output);
  EXPECT_EQ(j["plugin_abi_minor_version"].as<int>(), 2);  // 2.2: the rate triad
  std::map<std::string, bool> form;
  for (const auto& m : j["models"]) form[m["name"].as<std::string>()] = m["normal_form"].as<bool>();
  EXPECT_TRUE(form.at("linear21"));
  EXPECT_TRUE(form.at("full-matrix"));
  EXPECT_TRUE(form.at("polynomial"));
  EXPECT_FALSE(form.at("test-abi-2-0"));
}

TEST(Export, JsonNormalFormReproducesApply) {
  const ExampleFit& e = Example();
  const test::CommandResult r = test::RunIncal("export '" + e.coefficients + "' --format json", kSource);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const YAML::Node j = YAML::Load(r.output);
  EXPECT_EQ(j["fit_status"].as<std::string>(), "converged");
  EXPECT_EQ(j["coefficients_sha256"].as<std::string>().size(), 64u);
  ASSERT_EQ(j["temperature"]["order"].as<int>(), 0);
  ASSERT_EQ(j["alignment"]["form"].as<std::string>(), "small-angle");
  // docs/export.md's equations, read from the JSON alone.
  auto triad = [&](const char* name, const double* x) {
    const YAML::Node t = j[name];
    Eigen::Vector3d u = Eigen::Vector3d::Zero(), v;
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k <= t["power"].as<int>(); ++k) u[i] += t["poly"][0][k][i].as<double>() * std::pow(x[i], k);
    for (int i = 0; i < 3; ++i)
      v[i] = t["bias"][0][i].as<double>() + t["matrix"][0][3 * i].as<double>() * u[0] +
             t["matrix"][0][3 * i + 1].as<double>() * u[1] + t["matrix"][0][3 * i + 2].as<double>() * u[2];
    return v;
  };
  const YAML::Node q = j["alignment"]["q4_q5_q6_rad"][0];
  const double q4 = q[0].as<double>(), q5 = q[1].as<double>(), q6 = q[2].as<double>();
  Eigen::Matrix3d A;
  A << 1, q4, -q5, -q4, 1, q6, q5, -q6, 1;
  const Dataset& d = *e.applied.data;
  double worst = 0;
  for (size_t s = 0; s < d.size(); ++s) {
    worst = std::max(worst, Relative(triad("gravity", &d.raw_g[3 * s]), e.applied.stations.g[s]));
    worst = std::max(worst, Relative(A * triad("magnetic", &d.raw_b[3 * s]), e.applied.stations.b[s]));
  }
  EXPECT_LE(worst, 1e-12);
}

// imu_tk's CalibratedTriad file: misalignment T (3x3), scale K (3x3), bias b
// (3), whitespace-separated; a = T K (r - b). incal's G is a rotated: every
// length and every angle between stations must agree.
TEST(Export, ImuTkReproducesCorrectedVectorsUpToItsRotationGauge) {
  const ExampleFit& e = Example();
  const test::CommandResult r = test::RunIncal("export '" + e.coefficients + "' --format imu_tk", kSource);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::string text, line;
  std::istringstream lines(r.output);
  while (std::getline(lines, line))
    if (line.rfind("incal export:", 0) != 0) text += line + "\n";
  std::istringstream in(text);
  double v[21];
  for (double& x : v) ASSERT_TRUE(in >> x) << r.output;
  std::string rest, word;
  while (in >> word) rest += word + " ";
  EXPECT_EQ(rest.rfind("# incal ", 0), 0u) << "after the numbers, only the provenance: " << rest;
  EXPECT_NE(rest.find("sha256"), std::string::npos);
  EXPECT_NE(rest.find("fit status: converged"), std::string::npos);
  const Eigen::Matrix3d T = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(v);
  const Eigen::Matrix3d K = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(v + 9);
  const Eigen::Vector3d b(v[18], v[19], v[20]);
  EXPECT_EQ(T(1, 0), 0.0);
  EXPECT_EQ(T(2, 0), 0.0);
  EXPECT_EQ(T(2, 1), 0.0);
  EXPECT_EQ(K(0, 1), 0.0);
  const Dataset& d = *e.applied.data;
  std::vector<Eigen::Vector3d> a;
  for (size_t s = 0; s < d.size(); ++s)
    a.push_back(T * K * (Eigen::Vector3d(d.raw_g[3 * s], d.raw_g[3 * s + 1], d.raw_g[3 * s + 2]) - b));
  const auto& G = e.applied.stations.g;
  double worst = 0;
  for (size_t s = 0; s < a.size(); ++s)
    for (size_t t = s; t < a.size(); t += 7) worst = std::max(worst, std::abs(a[s].dot(a[t]) - G[s].dot(G[t])));
  EXPECT_LE(worst, 1e-12);  // |G| ~ 1
}

struct ParamFile {
  std::map<std::string, double> values;
  std::string text;
};

ParamFile ReadParams(const std::string& text) {
  ParamFile p;
  p.text = text;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("incal export", 0) == 0) continue;
    const size_t comma = line.find(',');
    p.values[line.substr(0, comma)] = std::stod(line.substr(comma + 1));
  }
  return p;
}

// ArduPilot's documented corrections: compass B = [[DIA_X, ODI_X, ODI_Y], [ODI_X, DIA_Y, ODI_Z],
// [ODI_Y, ODI_Z, DIA_Z]] (raw + OFS) in milligauss; accelerometer a = ACCSCAL (raw - ACCOFFS) in m/s^2.
void ArduPilotCorrect(const ParamFile& p, const double* rg, const double* rb, Eigen::Vector3d* g, Eigen::Vector3d* b) {
  auto v = [&](const std::string& k) { return p.values.at(k); };
  Eigen::Matrix3d S;
  S << v("COMPASS_DIA_X"), v("COMPASS_ODI_X"), v("COMPASS_ODI_Y"), v("COMPASS_ODI_X"), v("COMPASS_DIA_Y"),
      v("COMPASS_ODI_Z"), v("COMPASS_ODI_Y"), v("COMPASS_ODI_Z"), v("COMPASS_DIA_Z");
  const Eigen::Vector3d ofs(v("COMPASS_OFS_X"), v("COMPASS_OFS_Y"), v("COMPASS_OFS_Z"));
  *b = 100.0 * S * (Eigen::Vector3d(rb[0], rb[1], rb[2]) + ofs);  // milligauss -> nT
  const char* axes = "XYZ";
  for (int i = 0; i < 3; ++i)
    (*g)[i] = v(std::string("INS_ACCSCAL_") + axes[i]) * (rg[i] - v(std::string("INS_ACCOFFS_") + axes[i])) / 9.80665;
}

TEST(Export, ArduPilotRefusesWhatItCannotExpressAndStatesWhatApproximatingCosts) {
  const ExampleFit& e = Example();
  const test::CommandResult refused = test::RunIncal("export '" + e.coefficients + "' --format ardupilot", kSource);
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.output.find("not expressible in ArduPilot's form (magnetometer: a matrix that is not symmetric"),
            std::string::npos)
      << refused.output;
  EXPECT_NE(refused.output.find("--approximate"), std::string::npos);

  const test::CommandResult r =
      test::RunIncal("export '" + e.coefficients + "' --format ardupilot --approximate", kSource);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const ParamFile p = ReadParams(r.output);
  const Dataset& d = *e.applied.data;
  double azi = 0, field = 0;
  for (size_t s = 0; s < d.size(); ++s) {
    Eigen::Vector3d g, b;
    ArduPilotCorrect(p, &d.raw_g[3 * s], &d.raw_b[3 * s], &g, &b);
    const ComputedAngles a = InverseAngles(g, b), want = e.applied.stations.Angles(s);
    field = std::max(field, std::abs(b.norm() - e.applied.stations.b[s].norm()));
    if (want.inc_deg >= 5 && a.azi_deg) azi = std::max(azi, std::abs(WrapDegrees180(*a.azi_deg - *want.azi_deg)));
  }
  // The figures the file states are those its own values give (printed to 3 digits).
  char stated[120];
  std::snprintf(stated, sizeof stated, "azi %.3g deg", azi);
  EXPECT_NE(r.output.find(stated), std::string::npos) << stated << "\n" << r.output;
  std::snprintf(stated, sizeof stated, "|B| %.3g nT", field);
  EXPECT_NE(r.output.find(stated), std::string::npos) << stated << "\n" << r.output;
}

TEST(Export, ArduPilotWritesAnExpressibleModelExactly) {
  test::TempDir dir("export-ardupilot");
  // Scales and biases only (no cross-axis terms): ArduPilot's form, exactly.
  const std::string path = EditedCoefficients(dir, "coefficients.yaml", [](CoefficientsFile* c) {
    for (auto& p : c->parameters)
      if (p.name[0] == 'Q') p.value = 0;
  });
  const test::CommandResult r = test::RunIncal("export '" + path + "' --format ardupilot", kSource);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const ParamFile p = ReadParams(r.output);
  const ApplyResult want = Apply(path, kSource + "/data/example/stand.csv", test::BuildPlugins());
  const Dataset& d = *want.data;
  double worst = 0;
  for (size_t s = 0; s < d.size(); ++s) {
    Eigen::Vector3d g, b;
    ArduPilotCorrect(p, &d.raw_g[3 * s], &d.raw_b[3 * s], &g, &b);
    worst = std::max({worst, Relative(g, want.stations.g[s]), Relative(b, want.stations.b[s])});
  }
  EXPECT_LE(worst, 1e-6);  // the .param file's float32 values
}

TEST(Export, RefusesBadInputNamingIt) {
  const ExampleFit& e = Example();
  test::TempDir dir("export-bad");
  auto run = [&](const std::string& args) { return test::RunIncal("export " + args, kSource); };
  auto expect = [&](const test::CommandResult& r, int code, const std::string& text) {
    EXPECT_EQ(r.exit_code, code) << r.output;
    EXPECT_NE(r.output.find(text), std::string::npos) << "expected '" << text << "' in: " << r.output;
  };
  expect(run("'" + e.coefficients + "' --format jsn"), 2, "--format: unknown export format 'jsn'");
  expect(run("'" + e.coefficients + "' --format json --float"), 2, "--float: only for --format c");
  expect(run("'" + e.coefficients + "' --format c"), 2, "--out DIR is required");
  const std::string nc = EditedCoefficients(dir, "nc.yaml", [](CoefficientsFile* c) { c->status = "not_converged"; });
  expect(run("'" + nc + "' --format json"), 2, "is 'not_converged', not 'converged'");
  EXPECT_EQ(run("'" + nc + "' --format json --force").exit_code, 0);
  const std::string old = EditedCoefficients(dir, "old.yaml", [](CoefficientsFile* c) { c->incal_version = "0.1.0"; });
  expect(run("'" + old + "' --format json"), 2, "incal_version: written by incal 0.1.0, this is incal");
  const std::string missing = EditedCoefficients(dir, "missing.yaml", [](CoefficientsFile* c) { c->model_plugin = "cubic-spline"; });
  expect(run("'" + missing + "' --format json"), 2, "cubic-spline");
  const std::string abi20 = EditedCoefficients(dir, "abi20.yaml", [](CoefficientsFile* c) {
    c->model_plugin = "test-abi-2-0";
    c->triads = {"gravity"};
    c->parameters.resize(6);  // K_G*, B_G*: the test model's coefficients
  });
  expect(run("'" + abi20 + "' --format json --plugin-path '" INCAL_TEST_PLUGIN_DIR "'"), 2,
         "model 'test-abi-2-0' cannot state its correction in the normal form");
  const std::string nodata = EditedCoefficients(dir, "nodata.yaml", [](CoefficientsFile*) {});
  expect(run("'" + nodata + "' --format c --out '" + (dir.path() / "c").string() + "'"), 2, "give the stand data with --data CSV");
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "c"));
}

}  // namespace
}  // namespace incal
