// The fit config (spec/formats.md, "Fit config"), read strictly.
#ifndef INCAL_FIT_CONFIG_H_
#define INCAL_FIT_CONFIG_H_

#include <string>
#include <utility>
#include <vector>

#include "incal/dataset.h"
#include "incal/geometry.h"
#include "incal/plugin_options.h"
#include "incal/temperature_terms.h"

namespace YAML {
class Node;
}

namespace incal {

// `solver.bounds`: a coefficient name or group -> [lower, upper].
struct BoundSpec {
  std::string target;
  double lower = 0, upper = 0;
};

struct HoldoutSpec {
  enum Kind { kNone, kEvery, kFraction, kStations } kind = kNone;
  long every = 0;            // every k-th station (1-based positions k, 2k, ...)
  double fraction = 0.0;     // random fraction...
  unsigned long seed = 1;    // ...drawn with this seed
  std::vector<std::string> stations;  // by station id
};

// `objective.loss`: a robust loss on each station's residual block of a
// group, with its scale in multiples of that group's noise level.
struct LossSpec {
  std::string kind = "none";  // none | huber | cauchy
  double scale = 3.0;
};

struct ObjectiveSpec {
  std::string kind = "reference";
  LossSpec loss;
  // Residual scales in the reference's units; <= 0 means the default
  // (the reference total itself, so residuals are relative).
  double sigma_gravity = 0.0;
  double sigma_magnetic = 0.0;
};

struct FitConfig {
  std::string config_path;  // the file it came from, for messages
  DatasetSpec dataset;
  ReferenceField reference;
  PluginChoice model;
  TemperatureSpec temperature;     // model.temperature
  std::vector<std::string> fixed;  // coefficient names or groups
  bool allow_weak = false;         // model.allow_weak / --allow-weak
  PluginChoice solver;
  std::vector<BoundSpec> bounds;
  std::string strategy = "joint";
  ObjectiveSpec objective;
  HoldoutSpec holdout;
  double min_inclination_deg = 5.0;
  std::string output_dir;  // resolved against the config's folder
};

// Reads and validates a fit config; overrides are `a.b=value` (--set).
FitConfig LoadFitConfig(const std::string& path, const std::vector<std::string>& overrides = {});

// Resolves a path from a config against the config file's folder.
std::string ResolveRelativeTo(const std::string& config_path, const std::string& path);

// Reads `reference:` (shared with the simulate config).
class YamlReader;
ReferenceField ReadReference(const YamlReader& reader, const YAML::Node& node, const std::string& path);
// Reads `dataset.axes`: a preset name or a signed permutation list.
AxisMap ReadAxes(const YamlReader& reader, const YAML::Node& node, const std::string& path);

}  // namespace incal

#endif  // INCAL_FIT_CONFIG_H_
