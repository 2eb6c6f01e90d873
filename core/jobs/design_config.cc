// Reading the design config (configs/design.yaml documents every key).
#include "jobs/design_config.h"

#include <yaml-cpp/yaml.h>

#include <cmath>

#include "base/errors.h"
#include "base/number_text.h"
#include "data/dataset.h"
#include "io/paths.h"
#include "io/yaml_util.h"
#include "jobs/simulate_config.h"

namespace incal {
namespace {

constexpr EnumName<DesignTargetKind> kTargetKindNames[] = {{DesignTargetKind::kWeakLimits, "weak_limits"},
                                                           {DesignTargetKind::kSigmas, "sigmas"},
                                                           {DesignTargetKind::kAzimuthRms, "azimuth_rms"}};
// More candidates than this make the design's search (candidates x
// positions) slow beyond use; a stand has far fewer settings.
constexpr size_t kMaxCandidates = 200000;

// A list of angles, or {from, to, step} (to included when a step lands on it).
std::vector<double> AngleRange(const YamlReader& r, const YAML::Node& n, const std::string& key, double lo,
                               double hi) {
  std::vector<double> v;
  if (n.IsMap()) {
    r.CheckKeys(n, key, {"from", "to", "step"});
    for (const char* k : {"from", "to", "step"})
      if (!n[k]) r.Fail(key + "." + k, "missing; a range is {from, to, step} in degrees");
    const double from = r.Double(n["from"], key + ".from", lo, hi), to = r.Double(n["to"], key + ".to", lo, hi);
    const double step = r.Double(n["step"], key + ".step", 1e-3, 360);
    if (!(to >= from)) r.Fail(key + ".to", "expected to >= from");
    const long count = static_cast<long>(std::floor((to - from) / step + 1e-9)) + 1;
    for (long i = 0; i < count; ++i) v.push_back(from + i * step);
  } else {
    v = r.DoubleList(n, key);
    for (size_t i = 0; i < v.size(); ++i)
      if (!(v[i] >= lo && v[i] <= hi))
        r.Fail(key + "[" + std::to_string(i) + "]", "expected degrees in [" + FormatG(lo, 6) + ", " + FormatG(hi, 6) + "]");
  }
  if (v.empty()) r.Fail(key, "expected at least one angle");
  return v;
}

void ReadStand(const YamlReader& r, const YAML::Node& n, const std::string& path, DesignConfig* c) {
  if (!n.IsDefined()) r.Fail("stand", "missing; expected the stand's inclination_deg, toolface_deg and azimuth_deg "
                                      "(lists or {from, to, step}) or candidates (a CSV)");
  r.CheckKeys(n, "stand", {"inclination_deg", "toolface_deg", "azimuth_deg", "candidates", "temperatures_c", "repeat",
                           "max_positions", "cost"});
  // A key set to null (`--set stand.inclination_deg=null`) is not given.
  auto given = [&](const char* k) { return n[k] && !n[k].IsNull(); };
  const bool lists = given("inclination_deg") || given("toolface_deg") || given("azimuth_deg");
  if (given("candidates")) {
    if (lists) r.Fail("stand.candidates", "give either candidates or the angle lists, not both");
    DatasetSpec spec;
    spec.path = ResolveRelativeTo(path, r.String(n["candidates"], "stand.candidates"));
    c->candidates_path = spec.path;
    DatasetRequirements need;
    need.angles = true;
    try {
      c->candidates = ReadDataset(spec, need).angles;
    } catch (const DataError& e) {
      throw DataError(path + ": stand.candidates: " + e.what());
    }
    if (c->candidates.empty())
      throw ConfigError(path + ": stand.candidates: " + spec.path + " has no rows; expected the positions the stand "
                        "can set (inc, tf, azi columns)");
  } else {
    for (const char* k : {"inclination_deg", "toolface_deg", "azimuth_deg"})
      if (!given(k)) r.Fail(std::string("stand.") + k, "missing; expected a list of angles or {from, to, step}");
    const auto inc = AngleRange(r, n["inclination_deg"], "stand.inclination_deg", 0, 180);
    const auto tf = AngleRange(r, n["toolface_deg"], "stand.toolface_deg", 0, 360);
    const auto azi = AngleRange(r, n["azimuth_deg"], "stand.azimuth_deg", 0, 360);
    if (double(inc.size()) * tf.size() * azi.size() > kMaxCandidates)
      r.Fail("stand", "the lists make more than " + std::to_string(kMaxCandidates) + " candidate positions");
    for (double i : inc)
      for (double a : azi)
        for (double t : tf) c->candidates.push_back({i, t, a});
  }
  if (n["temperatures_c"]) {
    const std::vector<double> temps = r.DoubleList(n["temperatures_c"], "stand.temperatures_c");
    if (temps.empty()) r.Fail("stand.temperatures_c", "expected at least one temperature");
    for (size_t i = 0; i < temps.size(); ++i)
      if (!(temps[i] >= -273.15 && temps[i] <= 1000))
        r.Fail("stand.temperatures_c[" + std::to_string(i) + "]", "expected degrees C in [-273.15, 1000]");
    const std::vector<StandAngles> positions = c->candidates;
    c->candidates.clear();
    for (double t : temps)
      for (const StandAngles& a : positions) {
        c->candidates.push_back(a);
        c->candidate_temp_c.push_back(t);
      }
  }
  if (c->candidates.size() > kMaxCandidates)
    r.Fail("stand", std::to_string(c->candidates.size()) + " candidates; the limit is " +
                        std::to_string(kMaxCandidates));
  if (n["repeat"]) c->repeat = r.Int(n["repeat"], "stand.repeat", 1, 1000);
  if (n["max_positions"]) c->max_positions = r.Int(n["max_positions"], "stand.max_positions", 1, 1000000);
  if (const YAML::Node k = n["cost"]) {
    r.CheckKeys(k, "stand.cost", {"inclination", "toolface", "azimuth"});
    if (k["inclination"]) c->cost.inclination = r.Double(k["inclination"], "stand.cost.inclination", 0, 1e9);
    if (k["toolface"]) c->cost.toolface = r.Double(k["toolface"], "stand.cost.toolface", 0, 1e9);
    if (k["azimuth"]) c->cost.azimuth = r.Double(k["azimuth"], "stand.cost.azimuth", 0, 1e9);
  }
}

void ReadTarget(const YamlReader& r, const YAML::Node& n, DesignTarget* t) {
  if (!n.IsDefined()) return;  // the weak-coefficient limits
  r.CheckKeys(n, "target", {"kind", "sigmas", "azimuth_rms_deg", "min_redundancy"});
  if (n["kind"]) FromString(r.Choice(n["kind"], "target.kind", AllStrings<DesignTargetKind>()), &t->kind);
  if (n["sigmas"]) {
    if (t->kind != DesignTargetKind::kSigmas) r.Fail("target.sigmas", "only target.kind sigmas reads sigmas");
    r.RequireMap(n["sigmas"], "target.sigmas");
    for (const auto& kv : n["sigmas"]) {
      const std::string k = r.Key(kv.first, "target.sigmas");
      t->sigmas[k] = r.Double(kv.second, "target.sigmas." + k, 1e-300, 1e300);
    }
  }
  if (t->kind == DesignTargetKind::kSigmas && t->sigmas.empty())
    r.Fail("target.sigmas", "missing; expected {coefficient name: sigma in its unit, ...}");
  if (n["azimuth_rms_deg"]) {
    if (t->kind != DesignTargetKind::kAzimuthRms)
      r.Fail("target.azimuth_rms_deg", "only target.kind azimuth_rms reads azimuth_rms_deg");
    t->azimuth_rms_deg = r.Double(n["azimuth_rms_deg"], "target.azimuth_rms_deg", 1e-9, 180);
  }
  if (t->kind == DesignTargetKind::kAzimuthRms && !(t->azimuth_rms_deg > 0))
    r.Fail("target.azimuth_rms_deg", "missing; expected the predicted validation AZIM RMS to reach, degrees");
  if (n["min_redundancy"]) t->min_redundancy = r.Double(n["min_redundancy"], "target.min_redundancy", 1, 100);
}

DesignConfig ReadDesignConfig(const YAML::Node& root, const std::string& path,
                              const std::vector<std::string>& overrides) {
  YamlReader r(path, overrides);
  r.CheckKeys(root, "", {"output", "reference", "model", "raw_per_unit", "noise", "stand", "target"});
  DesignConfig c;
  c.config_path = path;
  c.fit.config_path = path;
  c.fit.overrides = overrides;
  c.fit.solver.plugin = "gauss-newton";
  c.output_dir = ResolveRelativeTo(path, "out/design");
  if (root["output"]) {
    r.CheckKeys(root["output"], "output", {"dir"});
    if (root["output"]["dir"]) c.output_dir = ResolveRelativeTo(path, r.String(root["output"]["dir"], "output.dir"));
  }
  c.fit.reference = ReadReference(r, root["reference"], "reference", true);
  ReadModelSection(r, root["model"], &c.fit);
  if (c.fit.allow_weak) r.Fail("model.allow_weak", "a design meets the weak limits; it does not fix what misses them");
  ReadRawPerUnit(r, root["raw_per_unit"], &c.raw_per_unit_g, &c.raw_per_unit_b);
  if (const YAML::Node n = root["noise"]) {
    r.CheckKeys(n, "noise", {"gravity", "magnetic"});
    if (n["gravity"]) c.noise_g = r.Double(n["gravity"], "noise.gravity", 1e-300, 1e9);
    if (n["magnetic"]) c.noise_b = r.Double(n["magnetic"], "noise.magnetic", 1e-300, 1e9);
  }
  ReadStand(r, root["stand"], path, &c);
  ReadTarget(r, root["target"], &c.target);
  if (c.fit.temperature.order > 0 && c.candidate_temp_c.empty())
    r.Fail("stand.temperatures_c", "missing; model.temperature needs the temperatures the stand runs at");
  std::string error;
  if (!c.fit.IsValid(&error)) throw ConfigError(error);
  return c;
}

}  // namespace

const char* ToString(DesignTargetKind v) { return NameOf(kTargetKindNames, v); }
bool FromString(const std::string& s, DesignTargetKind* v) { return ValueOf(kTargetKindNames, s, v); }
template <>
std::vector<std::string> AllStrings<DesignTargetKind>() { return NamesOf(kTargetKindNames); }

DesignConfig DesignConfigFromYaml(const YAML::Node& root, const std::string& path) {
  return YamlReader::Guarded(path, [&] { return ReadDesignConfig(root, path, {}); });
}

DesignConfig LoadDesignConfig(const std::string& path, const std::vector<std::string>& overrides) {
  YAML::Node root = YamlReader::LoadFile(path);
  YamlReader::ApplyOverrides(root, overrides);
  return YamlReader::Guarded(path, [&] { return ReadDesignConfig(root, path, overrides); });
}

}  // namespace incal
