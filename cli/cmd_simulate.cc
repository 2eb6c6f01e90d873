#include <cctype>
#include <cerrno>
#include <cstdio>
#include <filesystem>

#include "args.h"
#include "base/errors.h"
#include "commands.h"
#include "io/paths.h"
#include "jobs/simulate.h"

namespace incal {
namespace cli {
namespace {

int RunSimulate(const std::vector<std::string>& argv) {
  Args args("simulate", argv, {"--out", "--seed", "--set", "--plugin-path"}, {});
  args.ExpectPositionals(1, "incal simulate CONFIG [--out DIR] [--seed N] [--set KEY=VALUE ...]");
  SimulationConfig config = LoadSimulationConfig(args.positionals()[0], args.Values("--set"));
  if (args.Has("--out")) config.output_dir = AbsoluteNormalPath(args.Value("--out"));
  if (args.Has("--seed")) {
    const std::string s = args.Value("--seed");
    char* end = nullptr;
    errno = 0;
    const unsigned long long v = std::strtoull(s.c_str(), &end, 10);
    if (s.empty() || *end != '\0' || !std::isdigit(static_cast<unsigned char>(s[0])))
      throw UsageError("incal simulate: --seed: expected a whole number; got '" + s + "'");
    if (errno == ERANGE || v > 4294967295ull)
      throw UsageError("incal simulate: --seed: " + s + " is out of range; expected 0 to 4294967295 (as the "
                       "config's seed)");
    config.seed = static_cast<unsigned long>(v);
  }
  PluginRegistry plugins = LoadPlugins(args.Values("--plugin-path"));
  Simulation sim = Simulate(config, plugins);
  WriteSimulation(config, sim);
  std::printf("wrote %zu %s (model %s, seed %lu, %zu outliers) to %s/{%s,truth.yaml}\n", sim.data.size(),
              config.schedule.kind == ScheduleKind::kTumble ? "samples of a tumble" : "stations",
              config.model.plugin.c_str(), config.seed, sim.outlier_stations.size(), config.output_dir.c_str(),
              config.output_file.c_str());
  return 0;
}

}  // namespace

const Command kSimulateCommand = {
    "simulate", "make a synthetic calibration-stand dataset with known truth",
    "usage: incal simulate CONFIG [--out DIR] [--seed N] [--set KEY=VALUE ...] [--plugin-path DIR]\n\n"
    "Writes a stand dataset (CSV) and truth.yaml (the true coefficients by name) into output.dir\n"
    "(or --out DIR), as CONFIG says (see configs/simulate.yaml): a stand schedule, a true model\n"
    "(drawn with ISCWSA-like magnitudes or given), sensor noise, stand-angle noise and outliers.\n"
    "Exit codes: 0; 2 usage or config error; 4 plugin load error; 5 internal error; 6 the outputs\n"
    "could not be written.\n",
    RunSimulate};

}  // namespace cli
}  // namespace incal
