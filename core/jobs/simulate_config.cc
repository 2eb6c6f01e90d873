// Reading the simulate config (configs/simulate.yaml documents every key).
#include "jobs/simulate_config.h"

#include <yaml-cpp/yaml.h>

#include "base/errors.h"
#include "data/dataset.h"
#include "io/paths.h"
#include "io/yaml_util.h"
#include "jobs/simulate.h"

namespace incal {

namespace {

constexpr EnumName<ScheduleKind> kScheduleKindNames[] = {{ScheduleKind::kGrid, "grid"}, {ScheduleKind::kRandom, "random"},
                                                     {ScheduleKind::kFile, "file"}, {ScheduleKind::kTumble, "tumble"}};

void ReadModelSection(const YamlReader& r, const YAML::Node& root, SimulationConfig* c) {
  if (!root["model"]) r.Fail("model", "missing; expected model.plugin");
  r.CheckKeys(root["model"], "model", {"plugin", "options"});
  if (!root["model"]["plugin"]) r.Fail("model.plugin", "missing");
  c->model.plugin = r.String(root["model"]["plugin"], "model.plugin");
  c->model.options = r.OptionMap(root["model"]["options"], "model.options");
  ReadRawPerUnit(r, root["raw_per_unit"], &c->raw_per_unit_g, &c->raw_per_unit_b, &c->raw_per_unit_w);
}

void ReadTruth(const YamlReader& r, const YAML::Node& t, SimulationConfig* c) {
  r.CheckKeys(t, "truth", {"draw", "values"});
  if (const YAML::Node d = t["draw"]) {
    r.CheckKeys(d, "truth.draw",
                {"accel_bias_ms2", "accel_scale_ppm", "mag_bias_nT", "mag_scale_ppm", "angle_deg", "nonlinear_ppm",
                 "gyro_scale_ppm", "gyro_bias_rad_s"});
    auto get = [&](const char* k, double* v) {
      if (d[k]) *v = r.Double(d[k], std::string("truth.draw.") + k, 0, 1e9);
    };
    get("accel_bias_ms2", &c->draw.accel_bias_ms2);
    get("accel_scale_ppm", &c->draw.accel_scale_ppm);
    get("mag_bias_nT", &c->draw.mag_bias_nT);
    get("mag_scale_ppm", &c->draw.mag_scale_ppm);
    get("angle_deg", &c->draw.angle_deg);
    get("nonlinear_ppm", &c->draw.nonlinear_ppm);
    get("gyro_scale_ppm", &c->draw.gyro_scale_ppm);
    get("gyro_bias_rad_s", &c->draw.gyro_bias_rad_s);
  }
  if (const YAML::Node v = t["values"]) {
    r.RequireMap(v, "truth.values");
    for (const auto& kv : v) {
      const std::string k = r.Key(kv.first, "truth.values");
      c->values[k] = r.Double(kv.second, "truth.values." + k, -1e300, 1e300);
    }
  }
}

void ReadScheduleFile(const YamlReader& r, const YAML::Node& s, const std::string& config, ScheduleSpec* schedule) {
  if (!s["path"]) r.Fail("schedule.path", "missing; kind file reads the positions (inc, tf, azi columns) from a CSV");
  DatasetSpec spec;
  spec.path = ResolveRelativeTo(config, r.String(s["path"], "schedule.path"));
  schedule->path = spec.path;
  DatasetRequirements need;
  need.angles = true;
  Dataset d = ReadDataset(spec, need);
  if (d.size() == 0) throw DataError(spec.path + ": no rows; schedule.path needs at least one position");
  schedule->positions = std::move(d.angles);
  if (d.has_temp) schedule->temp_c = std::move(d.temp);
}

void ReadSchedule(const YamlReader& r, const YAML::Node& s, const std::string& config, ScheduleSpec* schedule) {
  r.CheckKeys(s, "schedule", {"kind", "inclination_deg", "toolface_deg", "azimuth_deg", "count", "repeat", "path",
                              "poses", "rate_hz", "init_s", "still_s", "motion_s", "turn_deg"});
  if (s["kind"]) FromString(r.Choice(s["kind"], "schedule.kind", AllStrings<ScheduleKind>()), &schedule->kind);
  auto angles = [&](const char* k, std::vector<double>* v, double lo, double hi) {
    if (!s[k]) return;
    *v = r.DoubleList(s[k], std::string("schedule.") + k);
    if (v->empty()) r.Fail(std::string("schedule.") + k, "expected at least one angle");
    for (size_t i = 0; i < v->size(); ++i)
      if ((*v)[i] < lo || (*v)[i] > hi)
        r.Fail(std::string("schedule.") + k + "[" + std::to_string(i) + "]",
               "expected degrees in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  };
  angles("inclination_deg", &schedule->inc_deg, 0, 180);
  angles("toolface_deg", &schedule->tf_deg, -360, 360);
  angles("azimuth_deg", &schedule->azi_deg, -360, 360);
  if (s["count"]) schedule->count = r.Int(s["count"], "schedule.count", 1, 100000000);
  if (s["repeat"]) schedule->repeat = r.Int(s["repeat"], "schedule.repeat", 1, 1000000);
  for (const char* k : {"poses", "rate_hz", "init_s", "still_s", "motion_s", "turn_deg"})
    if (s[k] && schedule->kind != ScheduleKind::kTumble)
      r.Fail(std::string("schedule.") + k, "only kind tumble takes it");
  if (s["poses"]) schedule->poses = r.Int(s["poses"], "schedule.poses", 2, 1000000);
  if (s["rate_hz"]) schedule->rate_hz = r.Double(s["rate_hz"], "schedule.rate_hz", 1, 1e5);
  if (s["init_s"]) schedule->init_s = r.Double(s["init_s"], "schedule.init_s", 0, 1e5);
  if (s["still_s"]) schedule->still_s = r.Double(s["still_s"], "schedule.still_s", 0, 1e5);
  if (s["motion_s"]) schedule->motion_s = r.Double(s["motion_s"], "schedule.motion_s", 1e-3, 1e5);
  if (s["turn_deg"]) {
    const std::vector<double> t = r.DoubleList(s["turn_deg"], "schedule.turn_deg");
    if (t.size() != 2 || !(t[0] > 0) || !(t[1] >= t[0]) || !(t[1] < 180))
      r.Fail("schedule.turn_deg", "expected [smallest, largest] turn in degrees, 0 < smallest <= largest < 180");
    schedule->turn_min_deg = t[0], schedule->turn_max_deg = t[1];
  }
  if (schedule->kind == ScheduleKind::kFile)
    ReadScheduleFile(r, s, config, schedule);
  else if (s["path"])
    r.Fail("schedule.path", "only kind file reads a schedule file");
}

void ReadNoiseAndOutliers(const YamlReader& r, const YAML::Node& root, SimulationConfig* c) {
  if (const YAML::Node n = root["noise"]) {
    r.CheckKeys(n, "noise", {"gravity", "magnetic", "stand_deg", "rate"});
    if (n["rate"]) c->noise_w = r.Double(n["rate"], "noise.rate", 0, 1e9);
    if (n["gravity"]) c->noise_g = r.Double(n["gravity"], "noise.gravity", 0, 1e9);
    if (n["magnetic"]) c->noise_b = r.Double(n["magnetic"], "noise.magnetic", 0, 1e9);
    if (n["stand_deg"]) c->noise_stand_deg = r.Double(n["stand_deg"], "noise.stand_deg", 0, 90);
  }
  if (const YAML::Node o = root["outliers"]) {
    r.CheckKeys(o, "outliers", {"count", "toolface_deg", "inclination_deg"});
    if (o["count"]) c->outliers = r.Int(o["count"], "outliers.count", 0, 100000000);
    if (o["toolface_deg"]) c->outlier_tf_deg = r.Double(o["toolface_deg"], "outliers.toolface_deg", -180, 180);
    if (o["inclination_deg"]) c->outlier_inc_deg = r.Double(o["inclination_deg"], "outliers.inclination_deg", -90, 90);
  }
}

void ReadTemperature(const YamlReader& r, const YAML::Node& t, TemperatureProfile* temperature) {
  r.CheckKeys(t, "temperature", {"values_c", "order", "reference_c", "drift"});
  if (!t["values_c"]) r.Fail("temperature.values_c", "missing; expected the stand temperatures in degrees C");
  temperature->values_c = r.DoubleList(t["values_c"], "temperature.values_c");
  if (temperature->values_c.empty()) r.Fail("temperature.values_c", "expected at least one temperature");
  if (t["order"]) temperature->order = static_cast<int>(r.Int(t["order"], "temperature.order", 0, 2));
  if (t["reference_c"]) temperature->reference_c = r.Double(t["reference_c"], "temperature.reference_c", -273.15, 1000);
  if (const YAML::Node d = t["drift"]) {
    r.CheckKeys(d, "temperature.drift", {"scale_ppm_per_c", "accel_bias_ms2_per_c", "mag_bias_nT_per_c", "angle_deg_per_c"});
    auto get = [&](const char* k, double* v) {
      if (d[k]) *v = r.Double(d[k], std::string("temperature.drift.") + k, 0, 1e9);
    };
    get("scale_ppm_per_c", &temperature->scale_ppm_per_c);
    get("accel_bias_ms2_per_c", &temperature->accel_bias_ms2_per_c);
    get("mag_bias_nT_per_c", &temperature->mag_bias_nT_per_c);
    get("angle_deg_per_c", &temperature->angle_deg_per_c);
  }
}

SimulationConfig ReadSimulationConfig(const YAML::Node& root, const std::string& path,
                                      const std::vector<std::string>& overrides = {}) {
  YamlReader r(path, overrides);
  r.CheckKeys(root, "", {"output", "seed", "reference", "model", "raw_per_unit", "truth", "schedule", "noise", "outliers", "temperature"});
  SimulationConfig c;
  c.config_path = path;
  c.output_dir = ResolveRelativeTo(path, "out/simulated");
  if (root["output"]) {
    r.CheckKeys(root["output"], "output", {"dir", "file"});
    if (root["output"]["dir"]) c.output_dir = ResolveRelativeTo(path, r.String(root["output"]["dir"], "output.dir"));
    if (root["output"]["file"]) c.output_file = r.String(root["output"]["file"], "output.file");
  }
  if (root["seed"]) c.seed = static_cast<unsigned long>(r.Int(root["seed"], "seed", 0, 4294967295L));
  // A tumble has no magnetometer: gravity alone is then enough.
  const bool tumble = root["schedule"] && root["schedule"].IsMap() && root["schedule"]["kind"] &&
                      root["schedule"]["kind"].IsScalar() && root["schedule"]["kind"].Scalar() == "tumble";
  c.reference = ReadReference(r, root["reference"], "reference", !tumble);
  if (tumble && !c.reference.has_gravity) r.Fail("reference.gravity", "missing; a tumble needs the gravity it turns");
  ReadModelSection(r, root, &c);
  if (const YAML::Node t = root["truth"]) ReadTruth(r, t, &c);
  if (const YAML::Node s = root["schedule"]) ReadSchedule(r, s, path, &c.schedule);
  ReadNoiseAndOutliers(r, root, &c);
  if (const YAML::Node t = root["temperature"]) ReadTemperature(r, t, &c.temperature);
  if (!c.schedule.temp_c.empty() && !c.temperature.values_c.empty())
    r.Fail("temperature.values_c", "the schedule file " + c.schedule.path +
                                       " gives each position's temperature (its temp column) already");
  return c;
}

}  // namespace

void ReadRawPerUnit(const YamlReader& r, const YAML::Node& n, double* per_unit_g, double* per_unit_b,
                    double* per_unit_w) {
  if (!n.IsDefined()) return;
  if (per_unit_w)
    r.CheckKeys(n, "raw_per_unit", {"gravity", "magnetic", "rate"});
  else
    r.CheckKeys(n, "raw_per_unit", {"gravity", "magnetic"});
  if (per_unit_w && n["rate"]) *per_unit_w = r.Double(n["rate"], "raw_per_unit.rate", 1e-12, 1e15);
  if (n["gravity"]) *per_unit_g = r.Double(n["gravity"], "raw_per_unit.gravity", 1e-12, 1e15);
  if (n["magnetic"]) *per_unit_b = r.Double(n["magnetic"], "raw_per_unit.magnetic", 1e-12, 1e15);
}

const char* ToString(ScheduleKind v) { return NameOf(kScheduleKindNames, v); }
bool FromString(const std::string& s, ScheduleKind* v) { return ValueOf(kScheduleKindNames, s, v); }
template <>
std::vector<std::string> AllStrings<ScheduleKind>() { return NamesOf(kScheduleKindNames); }

SimulationConfig SimulationConfigFromYaml(const YAML::Node& root, const std::string& path) {
  return YamlReader::Guarded(path, [&] { return ReadSimulationConfig(root, path); });
}

SimulationConfig LoadSimulationConfig(const std::string& path, const std::vector<std::string>& overrides) {
  YAML::Node root = YamlReader::LoadFile(path);
  YamlReader::ApplyOverrides(root, overrides);
  return YamlReader::Guarded(path, [&] { return ReadSimulationConfig(root, path, overrides); });
}

}  // namespace incal
