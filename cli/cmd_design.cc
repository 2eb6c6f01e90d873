#include <chrono>
#include <cstdio>

#include "args.h"
#include "commands.h"
#include "io/paths.h"
#include "jobs/design.h"
#include "jobs/design_outputs.h"
#include "progress_throttle.h"

namespace incal {
namespace cli {
namespace {

int RunDesignCommand(const std::vector<std::string>& argv) {
  Args args("design", argv, {"--out", "--compare", "--set", "--jobs", "--plugin-path"}, {"--quiet"});
  args.ExpectPositionals(1, "incal design CONFIG [--out DIR] [--compare SCHEDULE.csv] [--set KEY=VALUE ...] [--quiet]");
  const DesignConfig config = LoadDesignConfig(args.positionals()[0], args.Values("--set"));
  const std::string out = args.Has("--out") ? AbsoluteNormalPath(args.Value("--out")) : config.output_dir;
  DesignOptions options;
  if (args.Has("--compare")) options.compare_path = args.Value("--compare");
  options.jobs = args.Jobs();
  const bool quiet = args.Flag("--quiet");
  ProgressThrottle throttle(quiet, std::chrono::milliseconds(0));  // every step on a terminal
  options.progress = [&](const std::string& what) {
    if (throttle.Due()) std::fprintf(stderr, "incal design: %s\n", what.c_str());
  };
  PluginRegistry plugins = LoadPlugins(args.Values("--plugin-path"));
  const Design design = RunDesign(config, plugins, options);
  WriteDesignOutputs(design, config, out);
  if (quiet) return 0;
  std::fputs(DesignSummaryText(design, config).c_str(), stdout);
  std::printf("\nwrote %s/{schedule.csv,design.json,design.html}\n", out.c_str());
  return 0;
}

}  // namespace

const Command kDesignCommand = {
    "design", "design the fewest stand positions that determine a model to a target",
    "usage: incal design CONFIG [--out DIR] [--compare SCHEDULE.csv] [--set KEY=VALUE ...] [--jobs N]\n"
    "                    [--quiet] [--plugin-path DIR]\n\n"
    "Chooses, from the positions the stand can set (CONFIG's stand:), the fewest that meet the target\n"
    "(target: every coefficient's sigma within the weak-coefficient limits, explicit sigmas, or a\n"
    "predicted validation AZIM RMS), by greedy addition and exchange on the predicted sigmas of the\n"
    "linearised information matrix, in the order that costs least under stand.cost. Writes\n"
    "schedule.csv (inc, tf, azi in run order, which simulate's schedule {kind: file} and compare's\n"
    "coverage.schedule read), design.json and design.html (predicted sigmas and DEV/RB/AZIM errors,\n"
    "and how they fall as positions are added) into output.dir (or --out DIR), and prints a summary\n"
    "(see configs/design.yaml). --compare SCHEDULE.csv: the same predictions for an existing\n"
    "schedule, and how many designed positions reach its worst sigma/target and every one of its\n"
    "sigmas. --jobs N: threads ranking the candidates (the design does not depend on it). Progress\n"
    "goes to stderr (every step on a terminal, else every 5 s); --quiet prints nothing.\n"
    "Exit codes: 0; 2 usage or config error (also: the candidates cannot determine the model, naming the\n"
    "direction; or no schedule meets the target, naming the coefficient and its best sigma); 3 a\n"
    "candidates or --compare file cannot be read; 4 plugin load error; 5 internal error; 6 the outputs\n"
    "could not be written. Nothing is written on an error.\n",
    RunDesignCommand};

}  // namespace cli
}  // namespace incal
