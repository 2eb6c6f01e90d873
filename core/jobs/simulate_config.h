// A simulate config (docs/formats.md, "Simulate config"; configs/simulate.yaml
// shows every key): the schedule, the true model and how its truth is
// drawn, the noise, temperatures and mis-set stations.
#ifndef INCAL_JOBS_SIMULATE_CONFIG_H_
#define INCAL_JOBS_SIMULATE_CONFIG_H_

#include <map>
#include <string>
#include <vector>

#include "base/enum_names.h"
#include "fit/fit_config.h"
#include "geometry/geometry.h"
#include "plugin_host/plugin_options.h"

namespace YAML {
class Node;
}

namespace incal {

enum class ScheduleKind { kGrid, kRandom, kFile, kTumble };
const char* ToString(ScheduleKind v);  // grid | random | file | tumble
bool FromString(const std::string& s, ScheduleKind* v);
template <>
std::vector<std::string> AllStrings<ScheduleKind>();

struct ScheduleSpec {
  ScheduleKind kind = ScheduleKind::kGrid;
  std::vector<double> inc_deg = {15, 45, 75, 90, 105, 135, 165};
  std::vector<double> tf_deg = {0, 45, 90, 135, 180, 225, 270, 315};
  std::vector<double> azi_deg = {0, 90, 180, 270};
  long count = 200;  // random
  long repeat = 1;   // each grid (or file) position this many times
  // file: the positions of a CSV's inc, tf, azi columns in its row order
  // (a schedule `incal design` wrote, or any dataset), read with the config;
  // its temp column, when it has one, gives each position's temperature.
  std::string path;
  std::vector<StandAngles> positions;
  std::vector<double> temp_c;
  // tumble: a time series of still poses joined by turns (jobs/tumble_series.h).
  long poses = 30;
  double rate_hz = 100, init_s = 50, still_s = 3, motion_s = 4;
  double turn_min_deg = 45, turn_max_deg = 135;
};

// Magnitudes (1 sigma) of drawn truth; defaults from the ISCWSA MWD model.
struct TruthDraw {
  double accel_bias_ms2 = 0.004;
  double accel_scale_ppm = 500;
  double mag_bias_nT = 70;
  double mag_scale_ppm = 1600;
  double angle_deg = 0.2;  // non-orthogonality and misalignment
  double gyro_scale_ppm = 1000;   // the rate triad (group rate)
  double gyro_bias_rad_s = 0.005;
  // Higher-order response terms: each drawn so that its RMS effect on the
  // corrected vectors is this fraction of the triad's total (generic over
  // models, whatever the coefficient's unit).
  double nonlinear_ppm = 100;
};

// Hot/cold tumbles: the whole schedule is repeated at each temperature, and
// with order > 0 the truth drifts with temperature (temperature terms with
// these 1-sigma magnitudes per degree C; order 2 terms are 1/50 of them per
// degree C squared).
struct TemperatureProfile {
  std::vector<double> values_c;  // empty: no temperature column
  int order = 0;
  double reference_c = 25.0;
  double scale_ppm_per_c = 20;
  double accel_bias_ms2_per_c = 5e-5;
  double mag_bias_nT_per_c = 0.5;
  double angle_deg_per_c = 0.001;
};

struct SimulationConfig {
  std::string config_path;
  std::string output_dir;
  std::string output_file = "stand.csv";
  unsigned long seed = 1;
  ReferenceField reference;
  PluginChoice model;
  double raw_per_unit_g = 20000.0;  // counts per reference gravity unit
  double raw_per_unit_b = 0.5;      // counts per nT
  double raw_per_unit_w = 1.0;      // counts per rad/s
  TruthDraw draw;
  std::map<std::string, double> values;  // explicit truth, overrides drawn values
  ScheduleSpec schedule;
  double noise_g = 1e-4, noise_b = 20.0, noise_stand_deg = 0.0;
  double noise_w = 1e-3;  // rad/s per sample (tumble)
  TemperatureProfile temperature;
  long outliers = 0;
  double outlier_tf_deg = 10.0, outlier_inc_deg = 0.0;
};

// Reads `raw_per_unit:` (shared with the design config); absent: unchanged.
class YamlReader;
void ReadRawPerUnit(const YamlReader& reader, const YAML::Node& node, double* per_unit_g, double* per_unit_b,
                    double* per_unit_w = nullptr);

SimulationConfig LoadSimulationConfig(const std::string& path, const std::vector<std::string>& overrides = {});
// The same from a parsed document (`path` names it in messages).
SimulationConfig SimulationConfigFromYaml(const YAML::Node& root, const std::string& path);

}  // namespace incal

#endif  // INCAL_JOBS_SIMULATE_CONFIG_H_
