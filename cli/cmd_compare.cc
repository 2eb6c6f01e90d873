#include <chrono>
#include <cstdio>
#include <filesystem>

#include "args.h"
#include "commands.h"
#include "progress_throttle.h"
#include "io/paths.h"
#include "jobs/compare.h"
#include "jobs/compare_outputs.h"

namespace incal {
namespace cli {
namespace {

int RunCompare(const std::vector<std::string>& argv) {
  Args args("compare", argv, {"--out", "--jobs", "--set", "--plugin-path"}, {"--quiet"});
  args.ExpectPositionals(1, "incal compare CONFIG [--out DIR] [--jobs N] [--set KEY=VALUE ...]");
  const int jobs = args.Jobs();
  CompareConfig config = LoadCompareConfig(args.positionals()[0], args.Values("--set"));
  if (args.Has("--out")) config.output_dir = AbsoluteNormalPath(args.Value("--out"));
  PluginRegistry plugins = LoadPlugins(args.Values("--plugin-path"));
  for (const CompareVariant& v : config.variants)
    if (v.config) OpenPluginsOf(*v.config, plugins);

  const bool quiet = args.Flag("--quiet");
  ProgressThrottle throttle(quiet, std::chrono::milliseconds(0));  // one line per fit on a terminal
  CompareOptions options;
  options.jobs = jobs;
  options.progress = [&](const CompareProgress& p) {
    if (!throttle.Due(p.done == p.total)) return;
    std::fprintf(stderr, "[%zu/%zu%s] %s\n", p.done, p.total,
                 p.failed ? (", " + std::to_string(p.failed) + " not converged").c_str() : "", p.last.c_str());
  };
  Comparison c = RunComparison(config, plugins, options);
  WriteComparisonOutputs(c, config.output_dir);
  if (!quiet) std::printf("%s", ComparisonSummaryText(c).c_str());
  if (!quiet) std::printf("wrote %s/{comparison.csv,comparison.json,comparison.md,report.html}\n", config.output_dir.c_str());
  if (c.ExitCode() != 0)
    std::fprintf(stderr, "incal compare: some variants are not ranked (a fit did not converge); comparison.md says why\n");
  return c.ExitCode();
}

}  // namespace

const Command kCompareCommand = {
    "compare", "compare correction models, solvers and strategies on the same data",
    "usage: incal compare CONFIG [--out DIR] [--jobs N] [--set KEY=VALUE ...] [--plugin-path DIR]\n"
    "                            [--quiet]\n\n"
    "Fits every variant of CONFIG (YAML, see configs/compare.yaml and docs/compare.md) on every\n"
    "dataset and validation fold, with the same fit as `incal fit`, and writes comparison.csv,\n"
    "comparison.json, comparison.md and report.html into output.dir (or --out DIR), then prints the\n"
    "ranked table with each variant's difference from the best and its interval (a paired\n"
    "bootstrap over the held-out stations or folds: significance in CONFIG), which variants are the\n"
    "same as the best, and the recommended one: the fewest coefficients among those.\n"
    "--jobs N runs N fits at a time (default: the hardware threads); the numbers are\n"
    "the same for every N. A variant whose fit fails is a row with its reason, never an abort.\n"
    "--set overrides a key of CONFIG (e.g. --set validation.k=10).\n"
    "Exit codes: 0 every variant converged in every fold; 1 some did not (outputs say why); 2 usage\n"
    "or config error; 3 data error; 4 plugin error; 5 internal error; 6 outputs could not be written.\n"
    "On exit codes 2-5 nothing is written.\n",
    RunCompare};

}  // namespace cli
}  // namespace incal
