#include "incal/fit_config.h"

#include <filesystem>

#include "incal/errors.h"
#include "incal/yaml_util.h"

namespace incal {
namespace fs = std::filesystem;

std::string ResolveRelativeTo(const std::string& config_path, const std::string& path) {
  fs::path p(path);
  if (p.is_absolute()) return p.lexically_normal().string();
  return (fs::path(config_path).parent_path() / p).lexically_normal().string();
}

ReferenceField ReadReference(const YamlReader& r, const YAML::Node& node, const std::string& path) {
  ReferenceField f;
  if (!node.IsDefined()) r.Fail(path, "missing; expected gravity, field_nT and dip_deg");
  r.CheckKeys(node, path, {"gravity", "field_nT", "dip_deg", "declination_deg"});
  for (const char* k : {"gravity", "field_nT", "dip_deg"})
    if (!node[k]) r.Fail(path + "." + k, "missing");
  f.gravity = r.Double(node["gravity"], path + ".gravity", 1e-12, 1e12);
  f.field_nT = r.Double(node["field_nT"], path + ".field_nT", 1e-6, 1e9);
  f.dip_deg = r.Double(node["dip_deg"], path + ".dip_deg", -90, 90);
  if (node["declination_deg"])
    f.declination_deg = r.Double(node["declination_deg"], path + ".declination_deg", -180, 180);
  return f;
}

AxisMap ReadAxes(const YamlReader& r, const YAML::Node& node, const std::string& path) {
  if (!node.IsDefined() || node.IsNull()) return AxisMap();
  const std::string where = r.file() + ": " + path;
  if (node.IsScalar()) return AxisMap::FromPreset(node.Scalar(), where);
  return AxisMap::FromEntries(r.StringList(node, path), where);
}

namespace {

// Keys the spec defines for capabilities this build does not have yet are
// refused by name rather than silently ignored.
[[noreturn]] void NotYet(const YamlReader& r, const std::string& path, const std::string& what) {
  r.Fail(path, what + " is not available in this version of incal");
}

void ReadDatasetSection(const YamlReader& r, const YAML::Node& n, const std::string& config, FitConfig* c) {
  if (!n.IsDefined()) r.Fail("dataset", "missing; expected dataset.path");
  r.CheckKeys(n, "dataset", {"path", "columns", "axes", "static"});
  if (!n["path"]) r.Fail("dataset.path", "missing; expected the dataset CSV, relative to the config");
  c->dataset.path = ResolveRelativeTo(config, r.String(n["path"], "dataset.path"));
  if (n["columns"]) {
    const std::vector<std::string> names = {"gx", "gy", "gz", "bx", "by", "bz", "inc", "tf", "azi", "station", "temp", "t"};
    r.CheckKeys(n["columns"], "dataset.columns", names);
    for (const auto& kv : n["columns"]) {
      const std::string k = kv.first.as<std::string>();
      c->dataset.columns[k] = r.String(kv.second, "dataset.columns." + k);
    }
  }
  c->dataset.axes = ReadAxes(r, n["axes"], "dataset.axes");
  if (n["static"]) NotYet(r, "dataset.static", "static-interval detection on time series");
}

void ReadModelSection(const YamlReader& r, const YAML::Node& n, FitConfig* c) {
  if (!n.IsDefined()) r.Fail("model", "missing; expected model.plugin");
  r.CheckKeys(n, "model", {"plugin", "options", "temperature", "fixed", "allow_weak"});
  if (n["allow_weak"]) c->allow_weak = r.Choice(n["allow_weak"], "model.allow_weak", {"true", "false"}) == "true";
  if (!n["plugin"]) r.Fail("model.plugin", "missing; expected the name of a model plugin (see `incal plugins`)");
  c->model.plugin = r.String(n["plugin"], "model.plugin");
  c->model.options = r.OptionMap(n["options"], "model.options");
  if (const YAML::Node t = n["temperature"]) {
    r.CheckKeys(t, "model.temperature", {"order", "reference_c"});
    if (!t["order"]) r.Fail("model.temperature.order", "missing; expected 1 or 2");
    c->temperature.order = static_cast<int>(r.Int(t["order"], "model.temperature.order", 1, 2));
    if (t["reference_c"]) c->temperature.reference_c = r.Double(t["reference_c"], "model.temperature.reference_c", -273.15, 1000);
  }
  if (n["fixed"]) c->fixed = r.StringList(n["fixed"], "model.fixed");
}

void ReadSolverSection(const YamlReader& r, const YAML::Node& n, FitConfig* c) {
  c->solver.plugin = "gauss-newton";
  if (!n.IsDefined()) return;
  r.CheckKeys(n, "solver", {"plugin", "options", "bounds"});
  if (n["plugin"]) c->solver.plugin = r.String(n["plugin"], "solver.plugin");
  c->solver.options = r.OptionMap(n["options"], "solver.options");
  if (const YAML::Node b = n["bounds"]) {
    r.RequireMap(b, "solver.bounds");
    for (const auto& kv : b) {
      const std::string key = kv.first.as<std::string>(), path = "solver.bounds." + key;
      const std::vector<double> v = r.DoubleList(kv.second, path);
      if (v.size() != 2 || !(v[0] <= v[1]))
        r.Fail(path, "expected [lower, upper] with lower <= upper");
      c->bounds.push_back({key, v[0], v[1]});
    }
  }
}

void ReadObjectiveSection(const YamlReader& r, const YAML::Node& n, FitConfig* c) {
  if (!n.IsDefined()) return;
  r.CheckKeys(n, "objective", {"kind", "sigma", "loss", "estimate"});
  if (n["kind"]) c->objective.kind = r.Choice(n["kind"], "objective.kind", {"reference", "invariant"});
  if (c->objective.kind == "invariant") NotYet(r, "objective.kind", "the invariant (reference-free) objective");
  if (n["sigma"]) {
    r.CheckKeys(n["sigma"], "objective.sigma", {"gravity", "magnetic"});
    if (n["sigma"]["gravity"])
      c->objective.sigma_gravity = r.Double(n["sigma"]["gravity"], "objective.sigma.gravity", 1e-300, 1e300);
    if (n["sigma"]["magnetic"])
      c->objective.sigma_magnetic = r.Double(n["sigma"]["magnetic"], "objective.sigma.magnetic", 1e-300, 1e300);
  }
  if (const YAML::Node l = n["loss"]) {
    r.CheckKeys(l, "objective.loss", {"kind", "scale"});
    if (!l["kind"]) r.Fail("objective.loss.kind", "missing; expected huber, cauchy or none");
    c->objective.loss.kind = r.Choice(l["kind"], "objective.loss.kind", {"none", "huber", "cauchy"});
    if (l["scale"]) c->objective.loss.scale = r.Double(l["scale"], "objective.loss.scale", 1e-6, 1e6);
  }
  if (n["estimate"]) NotYet(r, "objective.estimate", "estimating the reference field");
}

void ReadEvaluationSection(const YamlReader& r, const YAML::Node& n, FitConfig* c) {
  if (!n.IsDefined()) return;
  r.CheckKeys(n, "evaluation", {"holdout", "min_inclination_deg"});
  if (n["min_inclination_deg"])
    c->min_inclination_deg = r.Double(n["min_inclination_deg"], "evaluation.min_inclination_deg", 0, 89);
  const YAML::Node h = n["holdout"];
  if (!h.IsDefined() || h.IsNull()) return;
  r.CheckKeys(h, "evaluation.holdout", {"every", "fraction", "seed", "stations"});
  const int kinds = (h["every"] ? 1 : 0) + (h["fraction"] ? 1 : 0) + (h["stations"] ? 1 : 0);
  if (kinds != 1) r.Fail("evaluation.holdout", "expected exactly one of every, fraction or stations");
  HoldoutSpec& s = c->holdout;
  if (h["every"]) {
    s.kind = HoldoutSpec::kEvery;
    s.every = r.Int(h["every"], "evaluation.holdout.every", 2, 1000000);
  } else if (h["fraction"]) {
    s.kind = HoldoutSpec::kFraction;
    s.fraction = r.Double(h["fraction"], "evaluation.holdout.fraction", 1e-9, 0.9);
  } else {
    s.kind = HoldoutSpec::kStations;
    s.stations = r.StringList(h["stations"], "evaluation.holdout.stations");
  }
  if (h["seed"]) {
    if (!h["fraction"]) r.Fail("evaluation.holdout.seed", "only meaningful with fraction");
    s.seed = static_cast<unsigned long>(r.Int(h["seed"], "evaluation.holdout.seed", 0, 4294967295L));
  }
}

}  // namespace

FitConfig LoadFitConfig(const std::string& path, const std::vector<std::string>& overrides) {
  YAML::Node root = YamlReader::LoadFile(path);
  YamlReader::ApplyOverrides(root, overrides);
  YamlReader r(path);
  r.CheckKeys(root, "", {"dataset", "reference", "model", "solver", "strategy", "objective", "evaluation", "output"});
  FitConfig c;
  c.config_path = path;
  ReadDatasetSection(r, root["dataset"], path, &c);
  c.reference = ReadReference(r, root["reference"], "reference");
  ReadModelSection(r, root["model"], &c);
  ReadSolverSection(r, root["solver"], &c);
  if (root["strategy"]) c.strategy = r.Choice(root["strategy"], "strategy", {"joint", "stepwise"});
  ReadObjectiveSection(r, root["objective"], &c);
  if (c.strategy == "stepwise" && c.objective.loss.kind != "none")
    r.Fail("objective.loss", "robust losses are available with strategy: joint only");
  if (c.strategy == "stepwise" && !c.bounds.empty())
    r.Fail("solver.bounds", "bounds are available with strategy: joint only");
  ReadEvaluationSection(r, root["evaluation"], &c);
  c.output_dir = ResolveRelativeTo(path, "out/" + c.model.plugin);
  if (root["output"]) {
    r.CheckKeys(root["output"], "output", {"dir"});
    if (root["output"]["dir"]) c.output_dir = ResolveRelativeTo(path, r.String(root["output"]["dir"], "output.dir"));
  }
  return c;
}

}  // namespace incal
