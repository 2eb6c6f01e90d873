// Where an end-to-end `incal fit` spends its time: each stage of the
// pipeline timed on its own, on a simulated dataset written to a temporary
// folder first (outside the timings). Prints a table; benchmarks/RESULTS.md
// ("End to end") records it.
//
//   build/bin/incal_pipeline_bench [STATIONS] [REPEATS] [THREADS]
//
// THREADS (default: the hardware threads) as `incal fit --jobs`.
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <thread>
#include <vector>

#include "fit/fit.h"
#include "fit/fit_stages.h"
#include "io/output_set.h"
#include "jobs/apply.h"
#include "jobs/simulate.h"
#include "outputs/coefficients_file.h"
#include "outputs/fit_outputs.h"
#include "outputs/fit_report_html.h"

namespace {

double MedianMs(int repeats, const std::function<void()>& f) {
  std::vector<double> t;
  for (int i = 0; i < repeats; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    t.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const long stations = argc > 1 ? std::atol(argv[1]) : 100000;
  const int repeats = argc > 2 ? std::atoi(argv[2]) : 3;
  const int threads = argc > 3 ? std::atoi(argv[3]) : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("incal-pipeline-bench-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  incal::PluginRegistry plugins(std::vector<std::string>{INCAL_BUILD_PLUGIN_DIR});

  incal::SimulationConfig sim;
  sim.config_path = "(bench)";
  sim.output_dir = dir.string();
  sim.model.plugin = "linear21";
  sim.schedule.kind = incal::ScheduleKind::kRandom;
  sim.schedule.count = stations;
  sim.seed = 7;
  incal::WriteSimulation(sim, incal::Simulate(sim, plugins));
  const std::string csv = (dir / "stand.csv").string();

  incal::FitConfig config;
  config.config_path = "(bench)";
  config.dataset.path = csv;
  config.model.plugin = "linear21";
  config.solver.plugin = "gauss-newton";
  config.holdout.kind = incal::HoldoutSpec::kEvery;
  config.holdout.every = 5;
  config.threads = threads;

  incal::DatasetRequirements need;
  need.gravity = need.magnetic = need.angles = true;
  std::shared_ptr<incal::Dataset> data;
  const double read = MedianMs(repeats, [&] { data = std::make_shared<incal::Dataset>(incal::ReadDataset(config.dataset, need, threads)); });
  incal::FitResult r;
  const double fit = MedianMs(repeats, [&] { r = incal::Fit(config, plugins, data); });
  // One evaluation of the normal equations, as each solver iteration does.
  incal::FitResult prepared;
  const incal::FitSetup setup = incal::PrepareFit(config, plugins, data, &prepared, nullptr);
  const auto problem = setup.Problem(*setup.objective, setup.map);
  std::vector<double> x[2] = {setup.map.ToFree(prepared.prepared.initial), setup.map.ToFree(prepared.prepared.initial)};
  x[1][0] *= 1.0 + 1e-9;  // alternately: the problem keeps the last x's result
  int which = 0;
  const double t_ne = MedianMs(4 * repeats, [&] { problem->NormalEquationsByGroup(x[which ^= 1].data()); });
  std::string stations_csv, report_json, coefficients, html;
  const double t_csv = MedianMs(repeats, [&] {
    stations_csv.clear();
    incal::WriteStationsCsv(
        *r.data, r.evaluation.after, &r, [&](const std::string& piece) { stations_csv += piece; }, 2048, threads);
  });
  const double t_json = MedianMs(repeats, [&] { report_json = incal::ReportJson(r); });
  const double t_yaml = MedianMs(repeats, [&] { coefficients = incal::ToCoefficientsFile(r).ToYaml(); });
  const double t_html = MedianMs(repeats, [&] { html = incal::FitReportHtml(r); });
  const std::string out = (dir / "out").string();
  const double t_write = MedianMs(repeats, [&] {
    incal::WriteOutputSet(out, {{"coefficients.yaml", coefficients}, {"report.json", report_json},
                                {"stations.csv", stations_csv}, {"report.html", html}},
                          incal::FitOutputNames());
  });
  const double total = MedianMs(repeats, [&] {
    incal::FitResult whole = incal::Fit(config, plugins);
    incal::WriteFitOutputs(whole, out, incal::Durability::kSyncEach, threads);
  });
  const double mb = static_cast<double>(fs::file_size(csv)) / 1e6;
  std::printf("incal pipeline, linear21 + gauss-newton, %ld stations (%.1f MB CSV), %d thread(s), median of %d\n",
              stations, mb, threads, repeats);
  std::printf("  %-44s %9s\n", "stage", "ms");
  std::printf("  %-44s %9.1f  (%.0f MB/s)\n", "read CSV (ReadDataset)", read, mb / (read / 1000));
  std::printf("  %-44s %9.1f\n", "Fit on the loaded data (all stages)", fit);
  std::printf("  %-44s %9.1f\n", "  of which the solver stages", r.time_fit_ms);
  std::printf("  %-44s %9.1f\n", "  of which prepare, assess, evaluate", fit - r.time_fit_ms);
  std::printf("  %-44s %9.1f  (%d iterations)\n", "  normal equations, one evaluation", t_ne, r.solve.iterations);
  std::printf("  %-44s %9.1f  (%.1f MB)\n", "stations.csv text", t_csv, stations_csv.size() / 1e6);
  std::printf("  %-44s %9.1f\n", "report.json text", t_json);
  std::printf("  %-44s %9.1f\n", "coefficients.yaml text", t_yaml);
  std::printf("  %-44s %9.1f  (%.1f MB)\n", "report.html text", t_html, html.size() / 1e6);
  std::printf("  %-44s %9.1f\n", "commit the set (write, SHA-256, fsync, swap)", t_write);
  std::printf("  %-44s %9.1f\n", "Fit(config) + WriteFitOutputs, end to end", total);
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  std::printf("  peak resident memory of this process: %.0f MB (%.0f B per station; the bench holds copies)\n",
              u.ru_maxrss / 1024.0, u.ru_maxrss * 1024.0 / stations);
  fs::remove_all(dir);
  return 0;
}
