// A design config (docs/design.md; configs/design.yaml shows every key):
// the fit a schedule is designed for (its model, fixed coefficients, weak
// limits, temperature terms, reference field), the tool's noise, what the
// stand can set and what each change of it costs, and the target.
#ifndef INCAL_JOBS_DESIGN_CONFIG_H_
#define INCAL_JOBS_DESIGN_CONFIG_H_

#include <map>
#include <string>
#include <vector>

#include "base/enum_names.h"
#include "fit/fit_config.h"
#include "geometry/geometry.h"

namespace YAML {
class Node;
}

namespace incal {

// The cost of one change of each stand axis between consecutive positions
// (a change of azimuth re-levels the stand; a toolface step is a turn).
struct AxisCosts {
  double inclination = 1, toolface = 1, azimuth = 1;
};

enum class DesignTargetKind { kWeakLimits, kSigmas, kAzimuthRms };
const char* ToString(DesignTargetKind v);  // weak_limits | sigmas | azimuth_rms
bool FromString(const std::string& s, DesignTargetKind* v);
template <>
std::vector<std::string> AllStrings<DesignTargetKind>();

struct DesignTarget {
  DesignTargetKind kind = DesignTargetKind::kWeakLimits;
  std::map<std::string, double> sigmas;  // kSigmas: by coefficient name, in its unit
  double azimuth_rms_deg = 0;            // kAzimuthRms: predicted validation AZIM RMS
  // Residuals at least this many times the free coefficients, so that the
  // fit's own noise estimate has degrees of freedom to spare.
  double min_redundancy = 2.0;
};

struct DesignConfig {
  std::string config_path;
  std::string output_dir;
  FitConfig fit;  // model, reference and weak limits of the fit designed for
  double raw_per_unit_g = 20000.0, raw_per_unit_b = 0.5;
  double noise_g = 1e-4, noise_b = 20.0;  // 1 sigma per axis: gravity unit, nT
  // Every position the stand can set, with its temperature when the model
  // has temperature terms (each position at each of stand.temperatures_c).
  std::vector<StandAngles> candidates;
  std::vector<double> candidate_temp_c;  // empty without temperatures
  std::string candidates_path;           // stand.candidates, when read from a CSV
  long repeat = 1;                       // readings per position
  long max_positions = 0;                // 0: as many as there are candidates
  AxisCosts cost;
  DesignTarget target;
};

DesignConfig LoadDesignConfig(const std::string& path, const std::vector<std::string>& overrides = {});
// The same from a parsed document (`path` names it and anchors its paths).
DesignConfig DesignConfigFromYaml(const YAML::Node& root, const std::string& path);

}  // namespace incal

#endif  // INCAL_JOBS_DESIGN_CONFIG_H_
