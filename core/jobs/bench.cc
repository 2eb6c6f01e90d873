// Running a benchmark suite: per scenario and tool, one simulated stand,
// the truth model's own fit (the accuracy floor and the efficiency bound),
// then every contestant's fit, all by the same Fit() as `incal fit`.
#include "jobs/bench.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <memory>
#include <mutex>
#include <thread>

#include "base/errors.h"
#include "base/parallel_for.h"
#include "fit/fit.h"
#include "fit/fit_config.h"
#include "geometry/statistics.h"
#include "plugin_host/model.h"
#include "plugin_host/solver.h"

namespace incal {
namespace {

// Held-out squared errors, pooled later over tools.
struct HeldOut {
  double ss[3] = {0, 0, 0};
  size_t n[3] = {0, 0, 0};
  void Add(const AngleErrorStats& a) {
    const SummaryStats* s[3] = {&a.inc, &a.tf, &a.azi};
    for (int k = 0; k < 3; ++k) ss[k] += s[k]->rms * s[k]->rms * s[k]->n, n[k] += s[k]->n;
  }
  double Rms(int k) const { return n[k] ? std::sqrt(ss[k] / n[k]) : 0.0; }
};

struct ContestantOnTool {
  bool converged = false, comparable = false;
  std::string reason;
  HeldOut held;
  std::vector<double> error, sigma;  // estimate - truth and sigma per coefficient (comparable models)
  double ms = 0;
};

struct ToolRun {
  HeldOut baseline;
  std::vector<double> baseline_variance;  // sigma^2 per coefficient of the truth model's fit
  std::vector<ContestantOnTool> contestants;
  std::string error;  // the simulation or the baseline failed
};

YAML::Node TruthModelNode(const SimulationConfig& sim) {
  YAML::Node n;
  n["model"]["plugin"] = sim.model.plugin;
  n["model"]["options"] = YAML::Node(YAML::NodeType::Map);
  for (const auto& o : sim.model.options) n["model"]["options"][o.first] = YAML::Load(o.second);
  if (sim.temperature.order > 0) {
    n["model"]["temperature"]["order"] = sim.temperature.order;
    n["model"]["temperature"]["reference_c"] = sim.temperature.reference_c;
  }
  n["solver"]["plugin"] = "gauss-newton";
  return n;
}

// Estimates compare with the truth coefficient by coefficient when the
// contestant fits the truth's coefficients (by name, so an out-of-tree
// plugin of the same form qualifies) against the stand's reference.
bool Comparable(const FitConfig& c, const FitResult& r, const Simulation& sim) {
  if (c.objective.kind != ObjectiveKind::kReference || !c.fixed.empty() || r.coefficients.size() != sim.names.size())
    return false;
  for (size_t i = 0; i < sim.names.size(); ++i)
    if (r.coefficients[i].name != sim.names[i]) return false;
  return true;
}

// "<cpu model>, <n> hardware threads" from /proc/cpuinfo (Linux).
std::string MachineName() {
  std::ifstream in("/proc/cpuinfo");
  std::string line, model = "unknown cpu";
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) {
      model = line.substr(line.find(':') + 2);
      break;
    }
  return model + ", " + std::to_string(std::thread::hardware_concurrency()) + " hardware threads";
}

std::string Iso8601Now() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

// The configs, built once per scenario x contestant, every one checked
// before anything runs: a mistake is exit 2, not a failed contestant.
struct BenchPlan {
  struct Entry {
    size_t contestant;
    FitConfig config;
  };
  std::vector<std::vector<Entry>> entries;  // per scenario, the contestants that enter it
  std::vector<FitConfig> baselines;         // per scenario, the truth model's fit
};

BenchPlan PlanBench(const BenchSuite& suite, const PluginRegistry& plugins) {
  BenchPlan plan;
  plan.entries.resize(suite.scenarios.size());
  for (size_t s = 0; s < suite.scenarios.size(); ++s) {
    const BenchScenario& sc = suite.scenarios[s];
    const std::string at = suite.path + " (scenarios[" + std::to_string(s) + "])";
    Model(plugins.Find(INCAL_PLUGIN_MODEL, sc.simulation.model.plugin, at + ": simulate.model.plugin"),
          sc.simulation.model.options, at + ": simulate.model.options");
    CheckSimulationConfig(sc.simulation, plugins);
    plan.baselines.push_back(
        FitConfigFromYaml(BenchFitNode(suite, sc, TruthModelNode(sc.simulation), sc.baseline), at + " baseline"));
    CheckFitConfig(plan.baselines.back(), plugins);
    for (size_t c = 0; c < suite.contestants.size(); ++c) {
      const BenchContestant& bc = suite.contestants[c];
      if (!Enters(bc, sc)) continue;
      FitConfig fc = FitConfigFromYaml(BenchFitNode(suite, sc, bc.fit, sc.fit), at + " x contestant " + bc.name);
      fc.start_perturbation = sc.start_perturbation;
      CheckFitConfig(fc, plugins);
      plan.entries[s].push_back({c, fc});
    }
  }
  return plan;
}

// One contestant's fit of one tool's data (simulated from `seed`, which
// also draws its perturbed start); a failure is its reason.
ContestantOnTool FitContestant(FitConfig fc, const PluginRegistry& plugins, const std::shared_ptr<Dataset>& dataset,
                               const Simulation& data, unsigned long seed) {
  ContestantOnTool o;
  fc.start_seed = seed;
  try {
    const FitResult r = Fit(fc, plugins, dataset);
    o.ms = r.time_total_ms;
    o.converged = r.ExitCode() == kExitSuccess;
    if (!o.converged) o.reason = std::string(ToString(r.status)) + ": " + r.status_message;
    o.held.Add(r.evaluation.after_holdout);
    o.comparable = Comparable(fc, r, data);
    if (o.converged && o.comparable)
      for (size_t i = 0; i < r.coefficients.size() && i < data.truth.size(); ++i) {
        o.error.push_back(r.coefficients[i].value - data.truth[i]);
        o.sigma.push_back(r.coefficients[i].sigma ? *r.coefficients[i].sigma : 0.0);
      }
  } catch (const Error& err) {
    o.reason = err.what();
  }
  return o;
}

// Tool m of scenario s: its simulated stand, the truth model's fit, then
// every contestant's; a failed simulation or baseline is the run's error.
ToolRun RunTool(const BenchSuite& suite, const BenchPlan& plan, const PluginRegistry& plugins, size_t s, size_t m) {
  const BenchScenario& sc = suite.scenarios[s];
  ToolRun run;
  run.contestants.resize(plan.entries[s].size());
  try {
    SimulationConfig sim = sc.simulation;
    sim.seed = sc.simulation.seed + 7919 * (suite.seed + m);  // a tool of its own per index
    const Simulation data = Simulate(sim, plugins);
    auto dataset = std::make_shared<Dataset>(data.data);
    const FitResult base = Fit(plan.baselines[s], plugins, dataset);
    run.baseline.Add(base.evaluation.after_holdout);
    for (const auto& c : base.coefficients) run.baseline_variance.push_back(c.sigma ? *c.sigma * *c.sigma : 0.0);
    for (size_t e = 0; e < plan.entries[s].size(); ++e)
      run.contestants[e] = FitContestant(plan.entries[s][e].config, plugins, dataset, data, sim.seed);
  } catch (const Error& err) {
    run.error = err.what();
  }
  return run;
}

// What a cell pools over its tools before its statistics.
struct CellPool {
  HeldOut held, base;
  std::vector<double> times;
  std::vector<std::vector<double>> errors;  // per coefficient, over tools
  std::vector<double> crb;                  // per coefficient, summed baseline variance
  size_t crb_n = 0;
};

void PoolTool(const ToolRun& run, size_t e, size_t m, BenchCell* cell, CellPool* pool) {
  ++cell->tools;
  if (!run.error.empty()) {
    cell->failures.push_back("tool " + std::to_string(m) + ": " + run.error);
    return;
  }
  const ContestantOnTool& o = run.contestants[e];
  if (!o.converged) {
    cell->failures.push_back("tool " + std::to_string(m) + ": " + o.reason);
    return;
  }
  ++cell->converged;
  cell->comparable = o.comparable;
  pool->times.push_back(o.ms);
  for (int k = 0; k < 3; ++k) {
    pool->held.ss[k] += o.held.ss[k], pool->held.n[k] += o.held.n[k];
    pool->base.ss[k] += run.baseline.ss[k], pool->base.n[k] += run.baseline.n[k];
  }
  if (!cell->comparable) return;
  pool->errors.resize(o.error.size());
  pool->crb.resize(o.error.size(), 0.0);
  for (size_t i = 0; i < o.error.size(); ++i) {
    pool->errors[i].push_back(o.error[i]);
    if (o.sigma[i] > 0) cell->z.push_back(o.error[i] / o.sigma[i]);
    if (i < run.baseline_variance.size()) pool->crb[i] += run.baseline_variance[i];
  }
  ++pool->crb_n;
}

void ScoreCell(const CellPool& pool, BenchCell* cell) {
  const HeldOut& held = pool.held;
  cell->rms_inc = held.Rms(0), cell->rms_tf = held.Rms(1), cell->rms_azi = held.Rms(2);
  auto ratio = [](double a, double b) { return b > 0 ? a / b : 0.0; };
  cell->ratio_inc = ratio(held.Rms(0), pool.base.Rms(0));
  cell->ratio_tf = ratio(held.Rms(1), pool.base.Rms(1));
  cell->ratio_azi = ratio(held.Rms(2), pool.base.Rms(2));
  if (!cell->z.empty()) {
    double sum = 0, sq = 0;
    size_t beyond = 0;
    for (double z : cell->z) sum += z, sq += z * z, beyond += std::fabs(z) > 3;
    cell->z_mean = sum / cell->z.size();
    cell->z_std = std::sqrt(std::max(0.0, sq / cell->z.size() - cell->z_mean * cell->z_mean));
    cell->z_beyond3 = static_cast<double>(beyond) / cell->z.size();
  }
  if (pool.crb_n >= 2) {
    // 1 / mean over coefficients of MSE / bound: the MSE (about the
    // truth) is unbiased over few tools, so its ratio is; the inverse
    // ratio would not be (E[1/chi2_k] != 1/k).
    double total = 0;
    size_t used = 0;
    for (size_t i = 0; i < pool.errors.size(); ++i) {
      double mse = 0;
      for (double x : pool.errors[i]) mse += x * x / pool.errors[i].size();
      if (pool.crb[i] > 0) total += mse / (pool.crb[i] / pool.crb_n), ++used;
    }
    cell->efficiency = used && total > 0 ? used / total : 0.0;
  }
  if (!pool.times.empty()) {
    cell->median_ms = Median(pool.times);
    cell->fits_per_s = cell->median_ms > 0 ? 1000.0 / cell->median_ms : 0.0;
  }
}

}  // namespace

int BenchResult::ExitCode() const {
  for (const auto& c : cells)
    if (c.converged != c.tools) return kExitNotConverged;
  return kExitSuccess;
}

BenchResult RunBench(const BenchSuite& suite, const PluginRegistry& plugins, const BenchOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  BenchResult out;
  out.suite = suite;
  out.quick = options.quick;
  out.date = Iso8601Now();
  out.command = options.command;
  out.commit = options.commit.empty() ? "unknown" : options.commit;
  out.machine = MachineName();
  const size_t M = options.quick ? suite.quick_tools : suite.tools;
  const BenchPlan plan = PlanBench(suite, plugins);

  const size_t tasks = suite.scenarios.size() * M;
  std::vector<ToolRun> runs(tasks);
  size_t done = 0;
  std::mutex progress_mutex;
  ParallelFor(options.jobs, tasks, [&](size_t task, int) {
    runs[task] = RunTool(suite, plan, plugins, task / M, task % M);
    if (options.progress) {  // one call at a time, so the callback needs no lock of its own
      std::lock_guard<std::mutex> lock(progress_mutex);
      options.progress(++done, tasks);
    }
  });

  for (size_t s = 0; s < suite.scenarios.size(); ++s)
    for (size_t e = 0; e < plan.entries[s].size(); ++e) {
      BenchCell cell;
      cell.scenario = suite.scenarios[s].name;
      cell.contestant = suite.contestants[plan.entries[s][e].contestant].name;
      CellPool pool;
      for (size_t m = 0; m < M; ++m) PoolTool(runs[s * M + m], e, m, &cell, &pool);
      ScoreCell(pool, &cell);
      out.cells.push_back(std::move(cell));
    }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace incal
