// Shared helpers for incal's tests: the build tree's plugins, simulated
// stands, temporary folders and running the `incal` executable.
#ifndef INCAL_TESTS_TEST_SUPPORT_H_
#define INCAL_TESTS_TEST_SUPPORT_H_

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "fit/fit.h"
#include "jobs/simulate.h"
#include "plugin_host/model.h"
#include "plugin_host/plugin_registry.h"
#include "problem/least_squares_problem.h"

namespace incal {
namespace test {

// `first`, then the plugins built in this tree, then the folders in
// INCAL_TEST_PLUGIN_PATH (colon-separated), so plugin authors can run the
// suites on their own plugins; INCAL_PLUGIN_PATH is deliberately not used.
// Every registry a test builds searches these.
inline std::vector<std::string> PluginDirs(std::vector<std::string> first = {}) {
  std::vector<std::string> dirs = std::move(first);
  dirs.push_back(INCAL_BUILD_PLUGIN_DIR);
  if (const char* extra = std::getenv("INCAL_TEST_PLUGIN_PATH")) {
    const std::string s = extra;
    for (size_t start = 0, colon; start <= s.size(); start = colon + 1) {
      colon = s.find(':', start);
      if (colon == std::string::npos) colon = s.size();
      if (colon > start) dirs.push_back(s.substr(start, colon - start));
    }
  }
  return dirs;
}

inline const PluginRegistry& BuildPlugins() {
  static const PluginRegistry registry(PluginDirs());
  return registry;
}

// A fresh, empty folder under the system temp dir, removed on destruction.
class TempDir {
 public:
  explicit TempDir(const std::string& tag) {
    static int counter = 0;
    path_ = std::filesystem::temp_directory_path() /
            ("incal-test-" + tag + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }
  const std::filesystem::path& path() const { return path_; }
  // Files in the folder, recursively (for "no outputs appear" checks).
  std::vector<std::string> Files() const {
    std::vector<std::string> out;
    for (const auto& e : std::filesystem::recursive_directory_iterator(path_))
      if (e.is_regular_file()) out.push_back(e.path().lexically_relative(path_).string());
    return out;
  }

 private:
  std::filesystem::path path_;
};

inline void WriteFile(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}
inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The fit config the CLI tests use beside a simulated stand (data/stand.csv).
constexpr const char* kStandFitConfig = R"(dataset: {path: data/stand.csv}
reference: {gravity: 1.0, field_nT: 50000.0, dip_deg: 60.0}
model: {plugin: linear21}
solver: {plugin: gauss-newton}
evaluation: {holdout: {every: 5}}
output: {dir: out}
)";

// A fit's stations.csv as `incal apply` writes it for the same data: without
// the split column and the fit-only trailing columns (before errors and
// normalised residuals).
inline std::string FitCsvAsApplyCsv(const std::string& fit_csv) {
  auto split = [](const std::string& line) {
    std::vector<std::string> f;
    for (size_t start = 0, comma;; start = comma + 1) {
      comma = line.find(',', start);
      f.push_back(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
      if (comma == std::string::npos) return f;
    }
  };
  std::istringstream in(fit_csv);
  std::string line, out;
  size_t keep = 0;
  for (bool header = true; std::getline(in, line); header = false) {
    const std::vector<std::string> f = split(line);
    if (header) keep = std::find(f.begin(), f.end(), "d_inc_before") - f.begin();
    for (size_t i = 0; i < std::min(keep, f.size()); ++i)
      if (i != 1) out += (i == 0 ? "" : ",") + f[i];
    out += "\n";
  }
  return out;
}

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

// Runs the incal executable with the given argument string in `cwd`, with
// `env` (VAR=value ...) added to its environment.
inline CommandResult RunIncal(const std::string& args, const std::string& cwd = ".", const std::string& env = "") {
  const std::string log = std::filesystem::temp_directory_path() /
                          ("incal-test-cmd-" + std::to_string(::getpid()) + ".log");
  const std::string cmd = "cd '" + cwd + "' && env " + env + " '" INCAL_CLI_PATH "' " + args + " > '" + log + "' 2>&1";
  const int status = std::system(cmd.c_str());
  CommandResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.output = ReadFile(log);
  std::filesystem::remove(log);
  return r;
}

// A simulation config for a linear21-like stand with the given noise; the
// schedule is the example grid (224 stations) unless changed by the caller.
inline SimulationConfig StandConfig(const std::string& model, const OptionList& options, unsigned long seed,
                                    double noise_g = 1e-4, double noise_b = 20.0) {
  SimulationConfig c;
  c.config_path = "(test)";
  c.output_dir = "/nonexistent";
  c.model.plugin = model;
  c.model.options = options;
  c.seed = seed;
  c.noise_g = noise_g;
  c.noise_b = noise_b;
  c.noise_stand_deg = 0.0;
  return c;
}

// The fit config matching a simulation (same model and reference).
inline FitConfig FitConfigFor(const SimulationConfig& sim, const std::string& solver = "gauss-newton") {
  FitConfig c;
  c.config_path = "(test)";
  c.reference = sim.reference;
  c.model = sim.model;
  c.solver.plugin = solver;
  return c;
}

// A simulated linear21 stand (StandConfig's, seed `seed`), its dataset and
// the fit config that matches it.
struct SimulatedStand {
  SimulationConfig sim_config;
  Simulation sim;
  std::shared_ptr<Dataset> data;
  FitConfig fit;
};

inline SimulatedStand MakeStand(unsigned long seed = 1) {
  SimulatedStand s;
  s.sim_config = StandConfig("linear21", {}, seed);
  s.sim = Simulate(s.sim_config, BuildPlugins());
  s.data = std::make_shared<Dataset>(s.sim.data);
  s.fit = FitConfigFor(s.sim_config);
  return s;
}

// A simulated linear21 stand written to dir/data/stand.csv, with dir/fit.yaml beside it.
inline void WriteStand(const TempDir& dir,
                       const std::vector<double>& toolfaces = {0, 45, 90, 135, 180, 225, 270, 315},
                       unsigned long seed = 7) {
  SimulationConfig sim = StandConfig("linear21", {}, seed);
  sim.schedule.tf_deg = toolfaces;
  sim.output_dir = dir / "data";
  WriteSimulation(sim, Simulate(sim, BuildPlugins()));
  WriteFile(dir / "fit.yaml", kStandFitConfig);
}

inline Dataset StandDataset(const TempDir& dir) {
  WriteStand(dir);
  DatasetSpec spec;
  spec.path = dir / "data/stand.csv";
  return ReadDataset(spec, {});
}

// Checks a problem's dense Jacobian at x against central differences of its
// residuals, column by column: |fd - J|_col <= rel |J|_col plus rounding
// (eps |r| / h). The step is relative to each coefficient.
inline void ExpectJacobianMatchesCentralDifferences(const LeastSquaresProblem& p, const std::vector<double>& x,
                                                    double rel) {
  const size_t m = p.num_residuals(), P = p.num_parameters();
  std::vector<double> jac(m * P), rp(m), rm(m);
  p.Jacobian(x.data(), nullptr, jac.data());
  for (size_t k = 0; k < P; ++k) {
    const double h = 1e-6 * std::max(std::fabs(x[k]), 1e-6);
    std::vector<double> xp = x, xm = x;
    xp[k] += h;
    xm[k] -= h;
    p.Residuals(xp.data(), rp.data());
    p.Residuals(xm.data(), rm.data());
    double d2 = 0, n2 = 0;
    for (size_t i = 0; i < m; ++i) {
      const double fd = (rp[i] - rm[i]) / (2 * h);
      d2 += (fd - jac[i * P + k]) * (fd - jac[i * P + k]);
      n2 += jac[i * P + k] * jac[i * P + k];
    }
    EXPECT_LE(std::sqrt(d2), rel * std::sqrt(n2) + 1e-16 / h * std::sqrt(double(m))) << "column " << k;
  }
}

// Evaluates two instances of a model (e.g. analytic and `jacobian: jet`)
// on the same stations and coefficients; outputs and Jacobians must agree.
// tol_g, tol_b: absolute tolerances on the corrected vectors (g, nT).
inline void ExpectSameEvaluation(const Model& a, const Model& b, const std::vector<double>& params,
                                 const Dataset& data, double tol_g, double tol_b) {
  const size_t n = data.size(), cg = a.columns(0).size(), cb = a.columns(1).size();
  std::vector<double> out[2][2], jac[2][2];
  for (int m = 0; m < 2; ++m) {
    out[m][0].resize(3 * n), out[m][1].resize(3 * n), jac[m][0].resize(3 * n * cg), jac[m][1].resize(3 * n * cb);
    incal_model_eval q{n, params.data(), 0, data.raw_g.data(), data.raw_b.data(), out[m][0].data(),
                       out[m][1].data(), jac[m][0].data(), jac[m][1].data(), nullptr, nullptr, nullptr};
    (m == 0 ? a : b).Evaluate(q);
  }
  for (int t = 0; t < 2; ++t) {
    for (size_t i = 0; i < out[0][t].size(); ++i) ASSERT_NEAR(out[0][t][i], out[1][t][i], t == 0 ? tol_g : tol_b) << i;
    for (size_t i = 0; i < jac[0][t].size(); ++i)
      ASSERT_NEAR(jac[0][t][i], jac[1][t][i], 1e-12 * (std::fabs(jac[1][t][i]) + 1)) << "triad " << t << " entry " << i;
  }
}

}  // namespace test
}  // namespace incal

#endif  // INCAL_TESTS_TEST_SUPPORT_H_
