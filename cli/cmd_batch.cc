#include <malloc.h>
#include <signal.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>

#include "args.h"
#include "commands.h"
#include "progress_throttle.h"
#include "io/output_set.h"
#include "io/paths.h"
#include "jobs/batch.h"

namespace incal {
namespace cli {
namespace {

std::atomic<bool> g_stop{false};

// The first SIGINT or SIGTERM lets running fits finish and starts no more;
// a second one ends the process at once (the default action).
extern "C" void OnStopSignal(int sig) {
  g_stop.store(true);
  signal(sig, SIG_DFL);
}

std::string Clock(double s) {
  if (!std::isfinite(s) || s < 0) return "--:--";
  char buf[32];
  const long t = std::lround(s);
  std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
  return buf;
}

// --outlier-threshold Z, or `otherwise`.
double OutlierThreshold(const Args& args, double otherwise) {
  return args.Has("--outlier-threshold") ? args.Number("--outlier-threshold", 0.5, 1e6) : otherwise;
}

int RunMerge(const Args& args) {
  const std::vector<std::string>& dirs = args.positionals();
  if (dirs.empty()) throw UsageError("incal batch --merge DIR... [--out DIR]: give the shards' output folders");
  const double threshold = OutlierThreshold(args, 3.5);
  const std::vector<BatchRow> rows = MergeBatchRows(dirs);
  const std::string out = args.Has("--out") ? AbsoluteNormalPath(args.Value("--out")) : dirs.front();
  WriteBatchSummary(rows, out, Shard{}, threshold);
  size_t failed = 0;
  for (const auto& r : rows) failed += r.exit_code != 0;
  std::printf("merged %zu datasets (%zu failed) from %zu folder(s) into %s/summary.{csv,json}\n", rows.size(), failed,
              dirs.size(), out.c_str());
  return failed ? 1 : 0;
}

#ifdef __GLIBC__
// Many small fits on several threads: memory they free is kept for the
// next dataset instead of going back to the system (main.cc's threshold
// suits one large fit), since unmapping it interrupts the other cores to
// flush their TLBs. Measured: a third of the batch's system time.
void KeepFreedMemoryForTheNextFit() {
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
}
#else
void KeepFreedMemoryForTheNextFit() {}
#endif

void StopOnSignals() {
  struct sigaction sa {};
  sa.sa_handler = OnStopSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

// A progress bar on a terminal (at most every 0.1 s), else a line every 5 s.
std::function<void(const BatchProgress&)> ProgressPrinter(bool quiet) {
  auto throttle = std::make_shared<ProgressThrottle>(quiet, std::chrono::milliseconds(100));
  return [throttle](const BatchProgress& p) {
    const bool end = p.done == p.total, terminal = throttle->terminal();
    if (!throttle->Due(end)) return;
    const double rate = p.elapsed_s > 0 ? p.done / p.elapsed_s : 0;
    const double eta = rate > 0 ? (p.total - p.done) / rate : NAN;
    if (terminal) {
      const int width = 30, filled = static_cast<int>(width * p.done / std::max<size_t>(1, p.total));
      std::fprintf(stderr, "\r[%s%s] %zu/%zu done, %zu failed, %zu left, %.0f/s, ETA %s ",
                   std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(), p.done, p.total,
                   p.failed, p.total - p.done, rate, Clock(eta).c_str());
      if (end) std::fprintf(stderr, "\n");
    } else {
      std::fprintf(stderr, "incal batch: %zu/%zu done, %zu failed, %zu resumed, %.0f/s, ETA %s\n", p.done, p.total,
                   p.failed, p.skipped, rate, Clock(eta).c_str());
    }
  };
}

void PrintOutcome(const BatchRun& run) {
  size_t resumed = 0;
  for (const auto& r : run.rows) resumed += r.resumed;
  std::printf("%zu datasets: %zu fitted, %zu resumed from complete outputs, %zu failed\n", run.rows.size(),
              run.rows.size() - resumed, resumed, run.failed);
  size_t listed = 0, refitted = 0;
  for (const auto& r : run.rows)
    if (!r.refit_reason.empty() && refitted++ < 20)
      std::printf("  fitted again: %s: %s\n", r.name.c_str(), r.refit_reason.c_str());
  if (refitted > 20) std::printf("  ... and %zu more fitted again (summary.json says why)\n", refitted - 20);
  for (const auto& r : run.rows)
    if (r.exit_code != 0 && listed++ < 20) std::printf("  failed: %s: %s: %s\n", r.name.c_str(), ToString(r.status), r.reason.c_str());
}

int RunBatch(const std::vector<std::string>& argv) {
  Args args("batch", argv, {"--out", "--jobs", "--shard", "--shard-count", "--set", "--plugin-path", "--outlier-threshold",
                             "--record"},
            {"--force", "--quiet", "--merge", "--durable"});
  if (args.Flag("--merge")) return RunMerge(args);
  args.ExpectPositionals(1, "incal batch CONFIG [--out DIR] [--jobs N] [--shard K/N] [--force]");
  BatchOptions options;
  options.jobs = args.Jobs();
  options.shard = ResolveShard(args.Has("--shard") ? args.Value("--shard") : "",
                               args.Has("--shard-count") ? args.Value("--shard-count") : "");
  const Shard& shard = options.shard;
  BatchConfig config = LoadBatchConfig(args.positionals()[0], args.Values("--set"));
  config.outlier_threshold = OutlierThreshold(args, config.outlier_threshold);
  if (args.Has("--out")) config.output_dir = AbsoluteNormalPath(args.Value("--out"));
  PluginRegistry plugins = LoadPlugins(args.Values("--plugin-path"));
  OpenPluginsOf(LoadFitConfig(config.base_path), plugins);  // a manifest's other plugins open unprobed
  KeepFreedMemoryForTheNextFit();

  // A summary from an earlier run must not stand beside outputs this run changes.
  const std::string stem = shard.sharded() ? "summary.shard-" + std::to_string(shard.index) + "-of-" +
                                                 std::to_string(shard.count)
                                           : "summary";
  EnsureWritableFolder(config.output_dir);
  for (const std::string& f : {stem + ".csv", stem + ".json", std::string(shard.sharded() ? "" : "outliers.csv")})
    if (!f.empty()) RemoveFileIfPresent(config.output_dir + "/" + f);

  StopOnSignals();
  options.force = args.Flag("--force");
  if (args.Has("--record")) options.record_db = AbsoluteNormalPath(args.Value("--record"));
  options.durable = args.Flag("--durable");
  options.stop = &g_stop;
  options.progress = ProgressPrinter(args.Flag("--quiet"));
  const BatchRun run = incal::RunBatch(config, plugins, options);
  if (run.interrupted) {
    std::fprintf(stderr, "\nincal batch: interrupted after %zu of the shard's datasets; their outputs are complete. "
                 "Run the same command again to resume.\n", run.rows.size());
    return run.ExitCode();
  }
  WriteBatchSummary(run.rows, config.output_dir, shard, config.outlier_threshold);
  PrintOutcome(run);
  std::printf("wrote %s/%s.{csv,json}%s\n", config.output_dir.c_str(), stem.c_str(), shard.sharded() ? "" : " and outliers.csv");
  return run.ExitCode();
}

}  // namespace

const Command kBatchCommand = {
    "batch", "fit many datasets with one config (a fleet), resumably and in parallel",
    "usage: incal batch CONFIG [--out DIR] [--jobs N] [--shard K/N] [--shard-count N] [--force] [--durable]\n"
    "                          [--set KEY=VALUE ...] [--outlier-threshold Z] [--plugin-path DIR] [--quiet]\n"
    "                          [--record DB]\n"
    "       incal batch --merge DIR... [--out DIR] [--outlier-threshold Z]\n\n"
    "--record DB (or history.db in the base config) records each tool's calibration in the\n"
    "history database DB once its outputs are complete; shards may record into one DB at once.\n"
    "Fits every dataset CONFIG lists (a glob, a list or a manifest CSV whose columns override\n"
    "config keys per dataset; see configs/batch.yaml and docs/batch.md) with its base fit config,\n"
    "in one process with --jobs N threads (default: the hardware threads). Each dataset's outputs\n"
    "go to output.dir/NAME as `incal fit` writes them; then summary.csv, summary.json and\n"
    "outliers.csv (tools whose coefficients lie far from the fleet). A dataset that fails is a\n"
    "summary row with its reason and never stops the others.\n"
    "SIGINT or SIGTERM: running fits finish, no more start, exit 130; run the same command again\n"
    "to resume (complete outputs made from the same config, data and plugins are kept and\n"
    "skipped; --force refits all). Outputs are synced to\n"
    "disk once at the end (--durable: every set as it is written, like `incal fit`).\n"
    "--shard K/N takes datasets K, K+N, K+2N, ...; without it SLURM_ARRAY_TASK_ID and\n"
    "SLURM_ARRAY_TASK_COUNT, or JOB_COMPLETION_INDEX with --shard-count N, are used. A shard\n"
    "writes summary.shard-K-of-N.*; --merge DIR... combines the shards' records into one summary.\n"
    "--outlier-threshold Z: the robust z beyond which a tool is named (default: the config's, 3.5).\n"
    "Exit codes: 0 every dataset converged; 1 some failed (the summary says which and why);\n"
    "2 usage or config error; 3 a manifest that cannot be read; 4 plugin error; 5 internal error;\n"
    "6 the output folder cannot be written, or a summary; 130 interrupted.\n",
    RunBatch};

}  // namespace cli
}  // namespace incal
