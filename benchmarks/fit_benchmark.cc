// Speed and memory (docs/bench.md, "Speed benchmarks"), one named case per
// model, solver and station count:
//
//   build/bin/incal_benchmarks --benchmark_counters_tabular=true
//   build/bin/incal_benchmarks --benchmark_filter='Solve/linear21/.*'
//
// Names: Solve/<model>/<solver>/<stations>, Evaluate/<model>/<what>/<stations>,
// Fit/<model>/<solver>/<stations>, ReadCsv/<stations>, WriteStationsCsv/<stations>,
// Batch/<datasets>x<stations>/jobs:<n>.
//
// Data is simulated outside the timed loops. "Solve" times the solver alone
// on the least-squares problem (what the prototypes measured);
// "Fit" times the whole library fit including covariance, identifiability
// and before/after statistics. peak_B_per_station is the peak heap growth
// during one solve (or fit) divided by the station count: memory beyond
// the input data. The per-thread batch scratch (a few hundred kB, the same
// for any station count) is already resident when this is measured.
#include <malloc.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include <benchmark/benchmark.h>

#include "fit/fit.h"
#include "fit/rate_series_fit.h"
#include "fit/static_fit.h"
#include "history/drift.h"
#include "history/history_db.h"
#include "jobs/batch.h"
#include "jobs/compare.h"
#include "jobs/design.h"
#include "jobs/design_outputs.h"
#include "jobs/simulate.h"
#include "outputs/fit_outputs.h"
#include "plugin_host/model.h"
#include "plugin_host/solver.h"
#include "plugin_host/temperature_terms.h"
#include "problem/least_squares_problem.h"
#include "problem/objective.h"
#include "problem/reference_objective.h"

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
  // The build tree's plugins first, then the usual search path (an
  // installed incal_benchmarks finds the installed ones).
  static const PluginRegistry r(PluginRegistry::SearchPath({INCAL_BUILD_PLUGIN_DIR}));
  return r;
}

// A benchmarked model: its plugin and options, and temperature terms.
struct ModelCase {
  std::string name;  // as in the benchmark's name
  PluginChoice model;
  int temperature_order = 0;
};

const std::vector<ModelCase>& Models() {
  static const std::vector<ModelCase> m = {
      {"linear21", {"linear21", {}}, 0},                                                    // 21
      {"full-matrix", {"full-matrix", {}}, 0},                                              // 24
      {"polynomial(order=3)", {"polynomial", {{"order", "3"}}}, 0},                          // 33
      {"linear21+T1", {"linear21", {}}, 1},                                                 // 42
      {"polynomial(order=5,matrix=full)", {"polynomial", {{"order", "5"}, {"matrix", "full"}}}, 0},  // 48
      {"polynomial(order=3)+T1", {"polynomial", {{"order", "3"}}}, 1},                       // 66
  };
  return m;
}

struct Bench {
  SimulationConfig sim_config;
  Simulation sim;
  std::shared_ptr<Dataset> data;
  FitConfig fit;
};

// n stations of a random schedule with the model's truth, simulated once.
const Bench& Data(const ModelCase& m, long n, const std::string& solver = "gauss-newton") {
  static std::map<std::string, Bench> cache;
  const std::string key = m.name + "/" + solver + "/" + std::to_string(n);
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  Bench b;
  b.sim_config.config_path = "(bench)";
  b.sim_config.model = m.model;
  b.sim_config.schedule.kind = ScheduleKind::kRandom;
  b.sim_config.schedule.count = m.temperature_order ? (n + 2) / 3 : n;  // three temperatures
  if (m.temperature_order) {
    b.sim_config.temperature.values_c = {5, 45, 85};
    b.sim_config.temperature.order = m.temperature_order;
  }
  b.sim_config.seed = 42;
  b.sim = Simulate(b.sim_config, Plugins());
  b.data = std::make_shared<Dataset>(b.sim.data);
  b.fit.config_path = "(bench)";
  b.fit.model = m.model;
  b.fit.solver.plugin = solver;
  b.fit.reference = b.sim_config.reference;
  b.fit.temperature = {m.temperature_order, 25.0};
  return cache.emplace(key, std::move(b)).first->second;
}
const Bench& Data(long n) { return Data(Models()[0], n); }

bool HaveSolver(const std::string& name) {
  for (const LoadedPlugin* p : Plugins().List(INCAL_PLUGIN_SOLVER))
    if (name == p->plugin->name) return true;
  return false;
}

// One solve from the uniform-scale start a fit uses (the solver alone).
void Solve(benchmark::State& state, const ModelCase& m, const std::string& solver_name) {
  if (!HaveSolver(solver_name)) {
    state.SkipWithError(("solver plugin " + solver_name + " not built").c_str());
    return;
  }
  const Bench& b = Data(m, state.range(0));
  Model model(Plugins().Find(INCAL_PLUGIN_MODEL, m.model.plugin), m.model.options, "bench");
  model.SetConstants(b.sim.constants);
  Solver solver(Plugins().Find(INCAL_PLUGIN_SOLVER, solver_name), {}, "bench");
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
}

// The whole library fit (covariance, identifiability, before/after statistics).
void WholeFit(benchmark::State& state, const ModelCase& m, const std::string& solver) {
  if (!HaveSolver(solver)) {
    state.SkipWithError(("solver plugin " + solver + " not built").c_str());
    return;
  }
  const Bench& b = Data(m, state.range(0), solver);
  size_t P = 0;
  for (auto _ : state) {
    FitResult r = Fit(b.fit, Plugins(), b.data);
    if (r.status != FitStatus::kConverged) state.SkipWithError(r.status_message.c_str());
    P = r.coefficients.size();
    benchmark::DoNotOptimize(r.assessment.final_params.data());
  }
  const long peak = PeakBytesDuring([&] { FitResult r = Fit(b.fit, Plugins(), b.data); });
  state.counters["coefficients"] = static_cast<double>(P);
  state.counters["peak_B_per_station"] = static_cast<double>(peak) / b.data->size();
  state.counters["fits_per_s"] = benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate);
}

// The model alone: one batched call over all stations, values only or with
// the Jacobian, through the plugin boundary.
void ModelEvaluate(benchmark::State& state, const OptionList& options, bool jacobian) {
  const Bench& b = Data(state.range(0));
  Model model(Plugins().Find(INCAL_PLUGIN_MODEL, "linear21"), options, "bench");
  const size_t n = b.data->size();
  std::vector<double> og(3 * n), ob(3 * n), jg(jacobian ? 27 * n : 0), jb(jacobian ? 36 * n : 0);
  incal_model_eval q{n, b.sim.truth.data(), 0, b.data->raw_g.data(), b.data->raw_b.data(), og.data(), ob.data(),
                     jacobian ? jg.data() : nullptr, jacobian ? jb.data() : nullptr, nullptr, nullptr, nullptr};
  for (auto _ : state) {
    model.Evaluate(q);
    benchmark::DoNotOptimize(og.data());
    benchmark::DoNotOptimize(jb.data());
  }
  state.counters["ns_per_station"] = benchmark::Counter(
      static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// The core's normal-equation accumulation per solver call (model + objective
// + J^T J), the hot path of every Gauss-Newton iteration.
void NormalEquations(benchmark::State& state, const ModelCase& m) {
  const Bench& b = Data(m, state.range(0));
  Model model(Plugins().Find(INCAL_PLUGIN_MODEL, m.model.plugin), m.model.options, "bench");
  model.SetConstants(b.sim.constants);
  auto objective = MakeReferenceObjective(*b.data, b.fit.reference, {}, true, true);
  std::unique_ptr<TemperatureTerms> terms;
  if (m.temperature_order > 0)
    terms = std::make_unique<TemperatureTerms>(b.fit.temperature, b.data->temp, model.num_parameters());
  std::vector<size_t> all(b.data->size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = i;
  LeastSquaresProblem problem(*b.data, model, *objective, all, ParameterMap::AllFree(b.sim.truth), terms.get());
  // Two points taken in turn: the problem keeps the last result for an
  // unchanged x (the solver's final point is assessed again), which would
  // otherwise be all this measured.
  std::vector<double> other = b.sim.truth;
  other[0] += 1e-9;
  bool flip = false;
  for (auto _ : state) {
    auto ne = problem.NormalEquationsByGroup((flip = !flip) ? other.data() : b.sim.truth.data());
    benchmark::DoNotOptimize(ne.data());
  }
  state.counters["coefficients"] = static_cast<double>(b.sim.truth.size());
  state.counters["ns_per_station"] = benchmark::Counter(
      static_cast<double>(all.size()), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// A folder of its own for files the benchmarks read and write.
std::string ScratchDir(const std::string& tag) {
  const std::string d = (std::filesystem::temp_directory_path() / ("incal-bench-" + std::to_string(::getpid()) + "-" + tag)).string();
  std::filesystem::create_directories(d);
  return d;
}

// The CSV reader on a stand file of n stations (MB/s of input).
void ReadCsv(benchmark::State& state) {
  const Bench& b = Data(state.range(0));
  const std::string dir = ScratchDir("read"), path = dir + "/stand.csv";
  { std::ofstream(path) << SimulationCsv(*b.data); }
  const auto bytes = static_cast<int64_t>(std::filesystem::file_size(path));
  DatasetSpec spec;
  spec.path = path;
  for (auto _ : state) {
    Dataset d = ReadDataset(spec, {});
    benchmark::DoNotOptimize(d.raw_g.data());
  }
  state.SetBytesProcessed(state.iterations() * bytes);
  std::filesystem::remove_all(dir);
}

// stations.csv of a fit of n stations, formatted into memory (MB/s of output).
void WriteStationsCsvRate(benchmark::State& state) {
  const Bench& b = Data(state.range(0));
  const FitResult r = Fit(b.fit, Plugins(), b.data);
  int64_t bytes = 0;
  for (auto _ : state) {
    bytes = 0;
    WriteStationsCsv(*r.data, r.evaluation.after, &r, [&](const std::string& piece) { bytes += piece.size(); });
  }
  state.SetBytesProcessed(state.iterations() * bytes);
}

// incal batch over a fleet of `datasets` simulated tools of `stations`
// stations each with every output, at state.range(0) jobs (fits per
// second), recording into a history database or not.
void BatchThroughput(benchmark::State& state, size_t datasets, size_t stations, bool record) {
  const std::string dir = ScratchDir("batch-" + std::to_string(state.range(0)));
  static std::map<std::pair<size_t, size_t>, std::string> fleets;  // made once: data/*.csv and the configs
  std::string& fleet = fleets[{datasets, stations}];
  if (fleet.empty()) {
    fleet = ScratchDir("fleet-" + std::to_string(datasets) + "x" + std::to_string(stations));
    std::filesystem::create_directories(fleet + "/data");
    for (size_t k = 0; k < datasets; ++k) {
      SimulationConfig sc;
      sc.config_path = "(bench)";
      sc.model.plugin = "linear21";
      sc.schedule.kind = ScheduleKind::kRandom;
      sc.schedule.count = stations;
      sc.seed = 100 + k;
      std::ofstream(fleet + "/data/tool" + std::to_string(k) + ".csv") << SimulationCsv(Simulate(sc, Plugins()).data);
    }
    std::ofstream(fleet + "/fit.yaml") << "dataset: {path: data/tool0.csv}\n"
                                          "reference: {gravity: 1.0, field_nT: 50000.0, dip_deg: 60.0}\n"
                                          "model: {plugin: linear21}\nevaluation: {holdout: {every: 5}}\n";
    std::ofstream(fleet + "/batch.yaml") << "base: fit.yaml\ndatasets: {glob: data/*.csv}\n";
  }
  BatchConfig config = LoadBatchConfig(fleet + "/batch.yaml");
  config.output_dir = dir + "/out";
  BatchOptions options;
  options.jobs = static_cast<int>(state.range(0));
  options.force = true;
  if (record) options.record_db = dir + "/history.db";
  for (auto _ : state) {
    BatchRun run = RunBatch(config, Plugins(), options);
    benchmark::DoNotOptimize(run.rows.data());
  }
  state.counters["fits_per_s"] =
      benchmark::Counter(static_cast<double>(datasets), benchmark::Counter::kIsIterationInvariantRate);
  std::filesystem::remove_all(dir);
}

// incal compare on a 224-station stand: three models with 5-fold validation
// (18 fits), and the share of the time its significance bootstrap takes at
// the default 2000 resamples (docs/compare.md, "Significance").
void CompareWithSignificance(benchmark::State& state) {
  const std::string dir = ScratchDir("compare");
  SimulationConfig sc;
  sc.config_path = "(bench)";
  sc.model.plugin = "linear21";
  sc.seed = 7;
  std::ofstream(dir + "/stand.csv") << SimulationCsv(Simulate(sc, Plugins()).data);
  std::ofstream(dir + "/fit.yaml") << "dataset: {path: stand.csv}\n"
                                      "reference: {gravity: 1.0, field_nT: 50000.0, dip_deg: 60.0}\n"
                                      "model: {plugin: linear21}\nevaluation: {holdout: {every: 5}}\n";
  std::ofstream(dir + "/compare.yaml") << "base: fit.yaml\n"
                                          "grid: {model: [linear21, full-matrix, {plugin: polynomial, options: {order: 3}}]}\n"
                                          "validation: {kind: kfold, k: 5}\n";
  const CompareConfig config = LoadCompareConfig(dir + "/compare.yaml");
  double total = 0, bootstrap = 0;
  for (auto _ : state) {
    const Comparison c = RunComparison(config, Plugins(), {static_cast<int>(state.range(0)), nullptr});
    total += c.time_ms;
    bootstrap += c.significance_ms;
  }
  state.counters["significance_ms"] = bootstrap / static_cast<double>(state.iterations());
  state.counters["significance_share"] = total > 0 ? bootstrap / total : 0;
  std::filesystem::remove_all(dir);
}

// The shipped design (configs/design.yaml), every output written, as
// `incal design` runs it; arg 0 jobs, arg 1 with --compare of the bundled
// example's 224-position schedule.
void ShippedDesign(benchmark::State& state) {
  const std::string dir = ScratchDir("design");
  const DesignConfig config = LoadDesignConfig(INCAL_SHIPPED_DESIGN);
  DesignOptions options;
  options.jobs = static_cast<int>(state.range(0));
  if (state.range(1)) options.compare_path = INCAL_EXAMPLE_STAND;
  size_t positions = 0;
  for (auto _ : state) {
    const Design d = RunDesign(config, Plugins(), options);
    WriteDesignOutputs(d, config, dir + "/out");
    positions = d.schedule.size();
  }
  state.counters["positions"] = static_cast<double>(positions);
  std::filesystem::remove_all(dir);
}

// imu_tk's Xsens recording, accelerometer and gyroscope (issue 27's speed
// figure): static detection, the 9 candidate accelerometer fits, the rate
// triad's fit and every output written, from the series already read
// (imu_tk's 0.48 s is its calibrateAccGyro, which starts from samples in
// memory too); read: 1 adds reading the two CSV files.
void XsensAccelGyro(benchmark::State& state) {
  const std::string dir = ScratchDir("xsens-gyro");
  FitConfig config = LoadFitConfig(INCAL_XSENS_GYRO_CONFIG);
  config.threads = static_cast<int>(state.range(0));
  const bool read = state.range(1) != 0;
  auto data = std::make_shared<Dataset>(ReadDataset(config.dataset, {}, config.threads));
  double rms = 0;
  for (auto _ : state) {
    const FitResult r = read ? Fit(config, Plugins()) : FitTimeSeries(config, Plugins(), *data);
    WriteFitOutputs(r, dir + "/out", Durability::kSyncEach, config.threads);  // as incal fit writes them
    rms = r.rate_series ? r.rate_series->rms_deg : 0;
  }
  state.counters["rate_rms_deg"] = rms;
  std::filesystem::remove_all(dir);
}

// A calibration of tool `tool` with 21 coefficients, its manifest hash unique.
CalibrationRecord SyntheticCalibration(long tool, long i) {
  CalibrationRecord r;
  r.manifest_sha256 = std::to_string(tool) + "-" + std::to_string(i);
  r.serial = "T" + std::to_string(tool);
  char date[32];
  std::snprintf(date, sizeof date, "2026-01-01T00:%02ld:%02ldZ", (i / 60) % 60, i % 60);
  r.calibrated_at = date;
  r.recorded_at = date;
  r.status = "converged";
  r.reference_gravity = 1.0;
  r.reference_field_nT = 50000.0;
  for (int k = 0; k < 21; ++k)
    r.coefficients.push_back({"C" + std::to_string(k), 1.0 + 1e-6 * static_cast<double>(i % 7), 1e-5, "g", "bias"});
  return r;
}

// One calibration recorded (its own transaction), per iteration.
void HistoryRecord(benchmark::State& state) {
  const std::string dir = ScratchDir("history-record");
  HistoryDb db(dir + "/h.db", HistoryDb::Mode::kWrite);
  long i = 0;
  for (auto _ : state) {
    const bool added = db.Record(SyntheticCalibration(i % 1000, i));
    benchmark::DoNotOptimize(added);
    ++i;
  }
  std::filesystem::remove_all(dir);
}

// `incal history` over state.range(0) calibrations of 1000 tools: the read
// and the drift analysis (the database built outside the timed loop).
void HistoryQuery(benchmark::State& state) {
  const long n = state.range(0);
  const std::string dir = ScratchDir("history-query");
  {
    HistoryDb db(dir + "/h.db", HistoryDb::Mode::kWrite);
    for (long i = 0; i < n; ++i) db.Record(SyntheticCalibration(i % 1000, i / 1000));
  }
  const HistoryDb db(dir + "/h.db", HistoryDb::Mode::kRead);
  for (auto _ : state) {
    const std::vector<ToolHistory> tools = AnalyseDrift(db.Calibrations(), DriftOptions{});
    benchmark::DoNotOptimize(tools.data());
  }
  std::filesystem::remove_all(dir);
}

void RegisterAll() {
  const std::vector<long> sizes = {100, 1000, 10000, 100000};
  for (const char* solver : {"gauss-newton", "ceres-lm", "ipopt"})
    for (size_t m = 0; m < 3; ++m) {
      auto* b = benchmark::RegisterBenchmark(("Solve/" + Models()[m].name + "/" + solver).c_str(),
                                             [m, solver](benchmark::State& s) { Solve(s, Models()[m], solver); });
      for (long n : sizes) b->Arg(n);
      b->Unit(benchmark::kMicrosecond);
    }
  for (const ModelCase& m : Models()) {
    auto* f = benchmark::RegisterBenchmark(("Fit/" + m.name + "/gauss-newton").c_str(),
                                           [&m](benchmark::State& s) { WholeFit(s, m, "gauss-newton"); });
    f->Arg(1000)->Unit(benchmark::kMillisecond);
    if (&m == &Models()[0]) f->Arg(100)->Arg(10000)->Arg(100000);
    benchmark::RegisterBenchmark(("NormalEquations/" + m.name).c_str(),
                                 [&m](benchmark::State& s) { NormalEquations(s, m); })
        ->Arg(1000)->Unit(benchmark::kMicrosecond);
  }
  for (const char* solver : {"ceres-lm", "ipopt"})
    benchmark::RegisterBenchmark((std::string("Fit/linear21/") + solver).c_str(),
                                 [solver](benchmark::State& s) { WholeFit(s, Models()[0], solver); })
        ->Arg(1000)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("Evaluate/linear21/values", [](benchmark::State& s) { ModelEvaluate(s, {}, false); })
      ->Arg(1000)->Arg(100000)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("Evaluate/linear21/analytic-jacobian",
                               [](benchmark::State& s) { ModelEvaluate(s, {}, true); })
      ->Arg(1000)->Arg(100000)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("Evaluate/linear21/jet-jacobian",
                               [](benchmark::State& s) { ModelEvaluate(s, {{"jacobian", "jet"}}, true); })
      ->Arg(1000)->Arg(100000)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("ReadCsv", ReadCsv)->Arg(100000)->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("WriteStationsCsv", WriteStationsCsvRate)->Arg(100000)->Unit(benchmark::kMillisecond);
  // 64 tools of 200 stations, and 256 of 24 (the smallest stand a fit
  // accepts with a holdout): near 1 000 fits per second, where the cost of
  // recording each calibration counts most (docs/history.md, "Speed").
  for (const auto& [datasets, stations] : {std::pair<size_t, size_t>{64, 200}, {256, 24}})
    for (bool record : {false, true}) {
      const std::string name = "Batch/" + std::to_string(datasets) + "x" + std::to_string(stations) +
                               (record ? "/record" : "") + "/jobs";
      benchmark::RegisterBenchmark(name.c_str(), [datasets = datasets, stations = stations, record](benchmark::State& s) {
        BatchThroughput(s, datasets, stations, record);
      })->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
    }
  benchmark::RegisterBenchmark("Compare/3x5fold/significance/jobs", CompareWithSignificance)
      ->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
  benchmark::RegisterBenchmark("Design/shipped", ShippedDesign)
      ->ArgsProduct({{1, 2}, {0, 1}})->ArgNames({"jobs", "compare"})->Unit(benchmark::kMillisecond)->UseRealTime();
  benchmark::RegisterBenchmark("Gyro/XsensAccelGyro", XsensAccelGyro)
      ->ArgsProduct({{1, 2}, {0, 1}})->ArgNames({"jobs", "read"})->Unit(benchmark::kMillisecond)->UseRealTime();
  benchmark::RegisterBenchmark("History/Record", HistoryRecord)->Unit(benchmark::kMicrosecond)->UseRealTime();
  benchmark::RegisterBenchmark("History/Query", HistoryQuery)->Arg(100000)->Unit(benchmark::kMillisecond)
      ->Iterations(3);
}

}  // namespace
}  // namespace incal

int main(int argc, char** argv) {
  incal::RegisterAll();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
