// A benchmark suite (docs/bench.md, "A suite"): scenarios (simulated stand
// families) and contestants (model + solver + strategy + objective).
#ifndef INCAL_JOBS_BENCH_CONFIG_H_
#define INCAL_JOBS_BENCH_CONFIG_H_

#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "jobs/simulate.h"

namespace incal {

struct BenchScenario {
  std::string name, description;
  SimulationConfig simulation;          // the stand family; truth drawn per tool from seed + tool
  std::vector<std::string> contestants;  // by name; empty: all
  double start_perturbation = 0;        // a poor start (FitConfig::start_perturbation)
  YAML::Node fit;                       // merged into every contestant's config (e.g. temperature terms)
  YAML::Node baseline;                  // merged into the truth model's own fit (e.g. a robust loss)
};

struct BenchContestant {
  std::string name;
  YAML::Node fit;                      // model, solver, strategy, objective: as in a fit config
  std::vector<std::string> scenarios;  // where it enters besides the scenarios that list it; "all"
};

// Whether a contestant enters a scenario: every one when the scenario lists
// none; otherwise those it lists and those that name it (or "all").
bool Enters(const BenchContestant& c, const BenchScenario& s);

struct BenchSuite {
  std::string path;
  size_t tools = 20, quick_tools = 4;  // M per scenario
  unsigned long seed = 1;
  double holdout_fraction = 0.25;      // held-out stations per tool, for accuracy
  std::vector<BenchScenario> scenarios;
  std::vector<BenchContestant> contestants;
  std::string output_dir;
};

// Reads and checks a suite; ConfigError naming the file and key otherwise.
// Every contestant's config is built once here, so a bad one fails early.
BenchSuite LoadBenchSuite(const std::string& path, const std::vector<std::string>& overrides = {});
// A contestant's fit config document for a scenario: the scenario's
// reference and the suite's holdout, then the contestant's keys, then the
// scenario's `fit`.
YAML::Node BenchFitNode(const BenchSuite& suite, const BenchScenario& scenario, const YAML::Node& contestant,
                        const YAML::Node& scenario_fit);

}  // namespace incal

#endif  // INCAL_JOBS_BENCH_CONFIG_H_
