// Synthetic calibration-stand datasets with known truth (`incal simulate`).
//
// For each station of the schedule the tool's actual angles are the
// recorded ones plus stand-setting noise (and, for outliers, a gross
// offset); the true vectors follow from the conventions' forward model plus
// white sensor noise in physical units; the raw readings are what the true
// model maps onto those vectors, found by Newton's method on the model
// itself (generic: it works for every model plugin, and a fit of the same
// model recovers the truth).
#ifndef INCAL_SIMULATE_H_
#define INCAL_SIMULATE_H_

#include <map>
#include <string>
#include <vector>

#include "data/dataset.h"
#include "fit/fit_config.h"
#include "jobs/simulate_config.h"
#include "plugin_host/plugin_registry.h"

namespace YAML {
class Node;
}

namespace incal {

// Largest schedule Simulate accepts (about 400 bytes per station while it runs).
constexpr long kMaxSimulatedStations = 50000000;

struct Simulation {
  Dataset data;
  std::vector<std::string> names;  // with temperature terms: X, X@T1, ...
  std::vector<double> truth;       // the true coefficients, in that order
  std::vector<std::string> constant_names;
  std::vector<double> constants;
  std::vector<std::string> outlier_stations;
};

Simulation Simulate(const SimulationConfig& config, const PluginRegistry& plugins);
// What Simulate refuses before it starts (the model plugin and its options,
// the size), for jobs that check every config before running any.
void CheckSimulationConfig(const SimulationConfig& config, const PluginRegistry& plugins);

// stand CSV and truth.yaml into config.output_dir, atomically.
void WriteSimulation(const SimulationConfig& config, const Simulation& sim);
std::string SimulationCsv(const Dataset& d);

}  // namespace incal

#endif  // INCAL_SIMULATE_H_
