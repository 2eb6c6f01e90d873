// The benchmark suite (`incal bench`, docs/bench.md): standard simulated
// scenarios x contestants (model + solver + strategy + options), each fitted
// on M simulated tools by the same Fit() as `incal fit`, scored on accuracy,
// the honesty of the sigmas, efficiency, robustness and speed.
//
//   incal::BenchSuite suite = incal::LoadBenchSuite("benchmarks/suite.yaml");
//   incal::BenchResult r = incal::RunBench(suite, plugins, {2, false, nullptr});
//   incal::WriteBenchOutputs(r, suite.output_dir);
#ifndef INCAL_BENCH_H_
#define INCAL_BENCH_H_

#include <functional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "base/json_writer.h"
#include "jobs/bench_config.h"
#include "jobs/simulate.h"
#include "plugin_host/plugin_registry.h"

namespace incal {

// One scenario x contestant over the suite's tools.
struct BenchCell {
  std::string scenario, contestant;
  size_t tools = 0, converged = 0;
  std::vector<std::string> failures;  // "tool 3: reason", one per failed tool
  // Held-out RMS (deg) pooled over the tools, and its ratio to the truth
  // model's own held-out RMS on the same stations (1 is the floor).
  double rms_inc = 0, rms_tf = 0, rms_azi = 0;
  double ratio_inc = 0, ratio_tf = 0, ratio_azi = 0;
  // z = (estimate - truth) / sigma over every coefficient of every
  // converged tool; only when the contestant's model is the truth's.
  bool comparable = false;
  std::vector<double> z;
  double z_mean = 0, z_std = 0, z_beyond3 = 0;  // z_beyond3: the share with |z| > 3
  // 1 / mean over coefficients of (mean square error of the estimates
  // about the truth) / (mean reported variance of the truth model's fit, the
  // Cramer-Rao proxy): 1 is efficient, below 1 wastes information.
  double efficiency = 0;
  double median_ms = 0, fits_per_s = 0;
};

struct BenchResult {
  BenchSuite suite;
  bool quick = false;
  std::string machine, date, commit, command;
  double seconds = 0;
  std::vector<BenchCell> cells;  // scenario-major, in the suite's order
  int ExitCode() const;          // 0, or 1 when some contestant failed on some tool
};

struct BenchOptions {
  int jobs = 1;
  bool quick = false;
  std::function<void(size_t done, size_t total)> progress;  // after each tool, under a lock
  std::string command, commit;  // for bench.json
};

BenchResult RunBench(const BenchSuite& suite, const PluginRegistry& plugins, const BenchOptions& options);

}  // namespace incal

#endif  // INCAL_BENCH_H_
