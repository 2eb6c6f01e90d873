// Speed and memory of linear21 + gauss-newton (issue: foundation).
//
//   build/bin/incal_benchmarks --benchmark_counters_tabular=true
//
// Data is simulated outside the timed loops. "Solve" times the solver alone
// on the least-squares problem (what the prototypes measured);
// "Fit" times the whole library fit including covariance, identifiability
// and before/after statistics. peak_B_per_station is the peak heap growth
// during one solve (or fit) divided by the station count: memory beyond
// the input data. The per-thread batch scratch (a few hundred kB, the same
// for any station count) is already resident when this is measured.
#include <benchmark/benchmark.h>

#include <malloc.h>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <string>

#include "incal/fit.h"
#include "incal/least_squares_problem.h"
#include "incal/model.h"
#include "incal/solver.h"
#include "incal/objective.h"
#include "incal/simulate.h"
#include "incal/temperature_terms.h"

namespace {

long StatusKb(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  const size_t n = std::strlen(key);
  while (std::getline(in, line))
    if (line.compare(0, n, key) == 0) return std::atol(line.c_str() + n + 1);
  return -1;
}

// Peak resident memory growth while fn runs, in bytes: freed memory is
// returned to the system first and the kernel's high-water mark reset
// (clear_refs 5), so this counts every allocation (Eigen's, the plugins')
// that fn touches, not only operator new.
template <class F>
long PeakBytesDuring(F fn) {
  malloc_trim(0);
  { std::ofstream("/proc/self/clear_refs") << "5"; }
  const long base = StatusKb("VmRSS:");
  fn();
  return (StatusKb("VmHWM:") - base) * 1024;
}

}  // namespace

namespace incal {
namespace {

const PluginRegistry& Plugins() {
  static const PluginRegistry r(std::vector<std::string>{INCAL_BUILD_PLUGIN_DIR});
  return r;
}

struct Bench {
  SimulationConfig sim_config;
  Simulation sim;
  std::shared_ptr<Dataset> data;
  FitConfig fit;
};

const Bench& Data(long n) {
  static std::map<long, Bench> cache;
  auto it = cache.find(n);
  if (it != cache.end()) return it->second;
  Bench b;
  b.sim_config.config_path = "(bench)";
  b.sim_config.model.plugin = "linear21";
  b.sim_config.schedule.kind = "random";
  b.sim_config.schedule.count = n;
  b.sim_config.seed = 42;
  b.sim = Simulate(b.sim_config, Plugins());
  b.data = std::make_shared<Dataset>(b.sim.data);
  b.fit.config_path = "(bench)";
  b.fit.model.plugin = "linear21";
  b.fit.solver.plugin = "gauss-newton";
  b.fit.reference = b.sim_config.reference;
  return cache.emplace(n, std::move(b)).first->second;
}

bool HaveSolver(const std::string& name) {
  for (const LoadedPlugin* p : Plugins().List(INCAL_PLUGIN_SOLVER))
    if (name == p->plugin->name) return true;
  return false;
}

// One solve of linear21 from the uniform-scale start a fit uses.
void SolveLinear21(benchmark::State& state, const std::string& solver_name, const OptionList& options) {
  if (!HaveSolver(solver_name)) {
    state.SkipWithError(("solver plugin " + solver_name + " not built").c_str());
    return;
  }
  const Bench& b = Data(state.range(0));
  Model model(Plugins().Find(INCAL_PLUGIN_MODEL, "linear21"), {}, "bench");
  Solver solver(Plugins().Find(INCAL_PLUGIN_SOLVER, solver_name), options, "bench");
  auto objective = MakeReferenceObjective(*b.data, b.fit.reference, {}, true, true);
  std::vector<size_t> all(b.data->size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = i;
  const double sg = 1.0 / b.sim_config.raw_per_unit_g, sb = 1.0 / b.sim_config.raw_per_unit_b;
  const std::vector<double> start = model.Nominal(sg, sb);
  LeastSquaresProblem problem(*b.data, model, *objective, all, ParameterMap::AllFree(start));
  SolveContext ctx;
  const incal_problem cp = problem.CProblem(&ctx);
  int iterations = 0;
  for (auto _ : state) {
    std::vector<double> x = start;
    incal_solve_summary s = solver.Solve(cp, x.data());
    iterations = s.iterations;
    if (s.status != INCAL_SOLVE_CONVERGED) state.SkipWithError(s.message);
    benchmark::DoNotOptimize(x.data());
  }
  const long peak = PeakBytesDuring([&] {
    std::vector<double> x = start;
    solver.Solve(cp, x.data());
  });
  state.counters["iterations"] = iterations;
  state.counters["peak_B_per_station"] = static_cast<double>(peak) / state.range(0);
  state.counters["ns_per_station"] =
      benchmark::Counter(static_cast<double>(state.range(0)), benchmark::Counter::kIsIterationInvariantRate |
                                                                  benchmark::Counter::kInvert);
  state.SetComplexityN(state.range(0));
}

#define INCAL_SOLVE_BENCH(label, solver, ...)                                                              \
  BENCHMARK_CAPTURE(SolveLinear21, label, solver, OptionList{__VA_ARGS__})                                 \
      ->Arg(100)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMicrosecond)->Complexity(benchmark::oN)
INCAL_SOLVE_BENCH(gauss_newton, "gauss-newton");
INCAL_SOLVE_BENCH(ceres_lm, "ceres-lm");
INCAL_SOLVE_BENCH(ceres_lm_dense_qr, "ceres-lm", {"linear_solver", "dense_qr"});
INCAL_SOLVE_BENCH(ceres_lm_one_block, "ceres-lm", {"block_stations", "0"});
INCAL_SOLVE_BENCH(ceres_lm_block_stations_1, "ceres-lm", {"block_stations", "1"});
INCAL_SOLVE_BENCH(ipopt, "ipopt");
BENCHMARK_CAPTURE(SolveLinear21, ipopt_limited_memory, "ipopt", OptionList{{"hessian_approximation", "limited-memory"}})
    ->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);

void BM_Fit_Linear21_GaussNewton(benchmark::State& state) {
  const Bench& b = Data(state.range(0));
  for (auto _ : state) {
    FitResult r = Fit(b.fit, Plugins(), b.data);
    if (r.status != FitStatus::kConverged) state.SkipWithError(r.status_message.c_str());
    benchmark::DoNotOptimize(r.final_params.data());
  }
  const long peak = PeakBytesDuring([&] { FitResult r = Fit(b.fit, Plugins(), b.data); });
  state.counters["peak_B_per_station"] = static_cast<double>(peak) / state.range(0);
}
BENCHMARK(BM_Fit_Linear21_GaussNewton)->Arg(100)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMicrosecond);

// The model alone: one batched call over all stations, values only or with
// the Jacobian, through the plugin boundary.
void ModelEvaluate(benchmark::State& state, const OptionList& options, bool jacobian) {
  const Bench& b = Data(state.range(0));
  Model model(Plugins().Find(INCAL_PLUGIN_MODEL, "linear21"), options, "bench");
  const size_t n = b.data->size();
  std::vector<double> og(3 * n), ob(3 * n), jg(jacobian ? 27 * n : 0), jb(jacobian ? 36 * n : 0);
  incal_model_eval q{n, b.sim.truth.data(), 0, b.data->raw_g.data(), b.data->raw_b.data(), og.data(), ob.data(),
                     jacobian ? jg.data() : nullptr, jacobian ? jb.data() : nullptr};
  for (auto _ : state) {
    model.Evaluate(q);
    benchmark::DoNotOptimize(og.data());
    benchmark::DoNotOptimize(jb.data());
  }
  state.counters["ns_per_station"] = benchmark::Counter(
      static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
void BM_Evaluate_Linear21_Values(benchmark::State& s) { ModelEvaluate(s, {}, false); }
void BM_Evaluate_Linear21_AnalyticJacobian(benchmark::State& s) { ModelEvaluate(s, {}, true); }
void BM_Evaluate_Linear21_JetJacobian(benchmark::State& s) { ModelEvaluate(s, {{"jacobian", "jet"}}, true); }
BENCHMARK(BM_Evaluate_Linear21_Values)->Arg(1000)->Arg(100000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Evaluate_Linear21_AnalyticJacobian)->Arg(1000)->Arg(100000)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Evaluate_Linear21_JetJacobian)->Arg(1000)->Arg(100000)->Unit(benchmark::kMicrosecond);

// The core's normal-equation accumulation per solver call (model + objective
// + J^T J), the hot path of every Gauss-Newton iteration.
void BM_NormalEquations_Linear21(benchmark::State& state) {
  const Bench& b = Data(state.range(0));
  Model model(Plugins().Find(INCAL_PLUGIN_MODEL, "linear21"), {}, "bench");
  auto objective = MakeReferenceObjective(*b.data, b.fit.reference, {}, true, true);
  std::vector<size_t> all(b.data->size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = i;
  LeastSquaresProblem problem(*b.data, model, *objective, all, ParameterMap::AllFree(b.sim.truth));
  for (auto _ : state) {
    auto ne = problem.NormalEquationsByGroup(b.sim.truth.data());
    benchmark::DoNotOptimize(ne.data());
  }
  state.counters["ns_per_station"] = benchmark::Counter(
      static_cast<double>(state.range(0)), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_NormalEquations_Linear21)->Arg(100)->Arg(1000)->Arg(100000)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace incal


namespace incal {
namespace {

// Cost against coefficient count: models, options and temperature terms.
struct ModelBench {
  const char* model;
  OptionList options;
  int temperature_order;
};

const ModelBench kModelBenches[] = {
    {"linear21", {}, 0},                                       // 21
    {"full-matrix", {}, 0},                                    // 24
    {"polynomial", {{"order", "3"}}, 0},                       // 33
    {"linear21", {}, 1},                                       // 42
    {"polynomial", {{"order", "5"}, {"matrix", "full"}}, 0},   // 48
    {"polynomial", {{"order", "3"}}, 1},                       // 66
};

const std::pair<Simulation, FitConfig>& ModelData(size_t which) {
  static std::map<size_t, std::pair<Simulation, FitConfig>> cache;
  auto it = cache.find(which);
  if (it != cache.end()) return it->second;
  const ModelBench& m = kModelBenches[which];
  SimulationConfig sc;
  sc.config_path = "(bench)";
  sc.model = {m.model, m.options};
  sc.schedule.kind = "random";
  sc.schedule.count = m.temperature_order ? 334 : 1000;  // about 1 000 stations either way
  if (m.temperature_order) {
    sc.temperature.values_c = {5, 45, 85};
    sc.temperature.order = m.temperature_order;
  }
  sc.seed = 7;
  FitConfig fc;
  fc.config_path = "(bench)";
  fc.model = sc.model;
  fc.solver.plugin = "gauss-newton";
  fc.reference = sc.reference;
  fc.temperature = {m.temperature_order, 25.0};
  return cache.emplace(which, std::make_pair(Simulate(sc, Plugins()), fc)).first->second;
}

void BM_Fit_ByCoefficientCount(benchmark::State& state) {
  const auto& [sim, fc] = ModelData(static_cast<size_t>(state.range(0)));
  auto data = std::make_shared<Dataset>(sim.data);
  size_t P = 0;
  int iterations = 0;
  for (auto _ : state) {
    FitResult r = Fit(fc, Plugins(), data);
    if (r.status != FitStatus::kConverged) state.SkipWithError(r.status_message.c_str());
    P = r.coefficients.size();
    iterations = r.iterations;
  }
  state.counters["coefficients"] = static_cast<double>(P);
  state.counters["iterations"] = iterations;
  state.counters["stations"] = static_cast<double>(data->size());
  const ModelBench& m = kModelBenches[state.range(0)];
  std::string label = m.model;
  for (const auto& o : m.options) label += " " + o.first + "=" + o.second;
  if (m.temperature_order) label += " +T" + std::to_string(m.temperature_order);
  state.SetLabel(label);
}
BENCHMARK(BM_Fit_ByCoefficientCount)->DenseRange(0, 5)->Unit(benchmark::kMillisecond);

// One normal-equation pass (model + Jacobian + accumulation) per station.
void BM_NormalEquations_ByCoefficientCount(benchmark::State& state) {
  const auto& [sim, fc] = ModelData(static_cast<size_t>(state.range(0)));
  Model model(Plugins().Find(INCAL_PLUGIN_MODEL, fc.model.plugin), fc.model.options, "bench");
  model.SetConstants(sim.constants);
  auto objective = MakeReferenceObjective(sim.data, fc.reference, {}, true, true);
  std::unique_ptr<TemperatureTerms> terms;
  if (fc.temperature.order > 0)
    terms = std::make_unique<TemperatureTerms>(fc.temperature, sim.data.temp, model.num_parameters());
  std::vector<size_t> all(sim.data.size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = i;
  LeastSquaresProblem problem(sim.data, model, *objective, all, ParameterMap::AllFree(sim.truth), terms.get());
  for (auto _ : state) {
    auto ne = problem.NormalEquationsByGroup(sim.truth.data());
    benchmark::DoNotOptimize(ne.data());
  }
  state.counters["coefficients"] = static_cast<double>(sim.truth.size());
  state.counters["ns_per_station"] = benchmark::Counter(
      static_cast<double>(all.size()), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_NormalEquations_ByCoefficientCount)->DenseRange(0, 5)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace incal

BENCHMARK_MAIN();
