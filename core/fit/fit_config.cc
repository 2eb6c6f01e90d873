#include "fit/fit_config.h"

#include "base/json_writer.h"
#include "fit/validation.h"

#include <cmath>
#include <filesystem>

#include "base/errors.h"
#include "base/text_match.h"
#include "io/paths.h"
#include "io/yaml_util.h"

namespace incal {
namespace fs = std::filesystem;

ReferenceField ReadReference(const YamlReader& r, const YAML::Node& node, const std::string& path,
                             bool require_all) {
  ReferenceField f;
  if (!node.IsDefined()) {
    if (require_all) r.Fail(path, "missing; expected gravity, field_nT and dip_deg");
    r.Fail(path, "missing; expected gravity (with an accelerometer), field_nT and dip_deg (with a magnetometer)");
  }
  r.CheckKeys(node, path, {"gravity", "field_nT", "dip_deg", "declination_deg"});
  if (require_all)
    for (const char* k : {"gravity", "field_nT", "dip_deg"})
      if (!node[k]) r.Fail(path + "." + k, "missing");
  // What is not given is NaN, so that a use of it could not pass unseen.
  f.has_gravity = static_cast<bool>(node["gravity"]);
  f.has_field = static_cast<bool>(node["field_nT"]);
  f.has_dip = static_cast<bool>(node["dip_deg"]);
  f.gravity = f.has_gravity ? r.Double(node["gravity"], path + ".gravity", 1e-12, 1e12) : NAN;
  f.field_nT = f.has_field ? r.Double(node["field_nT"], path + ".field_nT", 1e-6, 1e9) : NAN;
  f.dip_deg = f.has_dip ? r.Double(node["dip_deg"], path + ".dip_deg", -90, 90) : NAN;
  if (node["declination_deg"])
    f.declination_deg = r.Double(node["declination_deg"], path + ".declination_deg", -180, 180);
  return f;
}

ToolMetadata ReadTool(const YamlReader& r, const YAML::Node& n, const std::string& path) {
  ToolMetadata t;
  if (!n.IsDefined() || n.IsNull()) return t;
  r.CheckKeys(n, path, {"serial", "type", "operator", "stand", "date"});
  for (const auto& k : t.Fields())
    if (n[k.first]) *k.second = r.String(n[k.first], path + "." + k.first);
  return t;
}

AxisMap ReadAxes(const YamlReader& r, const YAML::Node& node, const std::string& path) {
  if (!node.IsDefined() || node.IsNull()) return AxisMap();
  const std::string where = r.file() + ": " + path;
  if (node.IsScalar()) return AxisMap::FromPreset(node.Scalar(), where);
  return AxisMap::FromEntries(r.StringList(node, path), where);
}

namespace {

void ReadStaticSection(const YamlReader& r, const YAML::Node& n, StaticSpec* s) {
  s->enabled = true;
  if (n.IsScalar() && n.Scalar() == "true") return;  // `static: true`: every default
  r.CheckKeys(n, "dataset.static",
              {"window_s", "threshold", "multipliers", "init_s", "min_interval_s", "min_intervals", "samples", "triad",
               "rate_bias", "max_motion_s"});
  if (n["window_s"]) s->window_s = r.Double(n["window_s"], "dataset.static.window_s", 1e-6, 1e6);
  if (n["threshold"]) {
    if (n["threshold"].IsScalar() && n["threshold"].Scalar() == "auto")
      s->threshold = 0;
    else
      s->threshold = r.Double(n["threshold"], "dataset.static.threshold", 1e-300, 1e300);
  }
  if (n["multipliers"]) {
    s->multipliers = r.DoubleList(n["multipliers"], "dataset.static.multipliers");
    if (s->multipliers.empty()) r.Fail("dataset.static.multipliers", "expected at least one multiplier");
    for (double m : s->multipliers)
      if (!(m > 0)) r.Fail("dataset.static.multipliers", "every multiplier must be > 0");
  }
  if (n["init_s"]) s->init_s = r.Double(n["init_s"], "dataset.static.init_s", 0, 1e9);
  if (n["min_interval_s"]) s->min_interval_s = r.Double(n["min_interval_s"], "dataset.static.min_interval_s", 0, 1e9);
  if (n["min_intervals"])
    s->min_intervals = static_cast<size_t>(r.Int(n["min_intervals"], "dataset.static.min_intervals", 1, 1000000));
  if (n["samples"]) s->every_sample = r.Choice(n["samples"], "dataset.static.samples", {"means", "all"}) == "all";
  if (n["rate_bias"])
    s->rate_bias_fitted = r.Choice(n["rate_bias"], "dataset.static.rate_bias", {"initial_period", "fitted"}) == "fitted";
  if (n["max_motion_s"]) s->max_motion_s = r.Double(n["max_motion_s"], "dataset.static.max_motion_s", 1e-3, 1e6);
  if (n["triad"]) {
    Triad t;
    FromString(r.Choice(n["triad"], "dataset.static.triad", AllStrings<Triad>()), &t);
    s->triad = t;
  }
}

void ReadDatasetSection(const YamlReader& r, const YAML::Node& n, const std::string& config, FitConfig* c) {
  if (!n.IsDefined()) r.Fail("dataset", "missing; expected dataset.path");
  r.CheckKeys(n, "dataset", {"path", "columns", "axes", "static", "max_mb", "rates"});
  if (n["max_mb"]) c->dataset.max_bytes = static_cast<uint64_t>(r.Int(n["max_mb"], "dataset.max_mb", 1, 1L << 30)) << 20;
  if (!n["path"]) r.Fail("dataset.path", "missing; expected the dataset CSV, relative to the config");
  c->dataset.path = ResolveRelativeTo(config, r.String(n["path"], "dataset.path"));
  if (n["columns"]) {
    const std::vector<std::string> names = {"gx", "gy", "gz", "bx", "by", "bz", "wx", "wy", "wz",
                                            "inc", "tf", "azi", "station", "temp", "t"};
    r.CheckKeys(n["columns"], "dataset.columns", names);
    for (const auto& kv : n["columns"]) {
      const std::string k = r.Key(kv.first, "dataset.columns");
      c->dataset.columns[k] = r.String(kv.second, "dataset.columns." + k);
    }
  }
  if (const YAML::Node w = n["rates"]) {
    r.CheckKeys(w, "dataset.rates", {"path", "columns"});
    if (!w["path"]) r.Fail("dataset.rates.path", "missing; expected the rate gyro's CSV (t, wx, wy, wz), relative to the config");
    c->dataset.rates_path = ResolveRelativeTo(config, r.String(w["path"], "dataset.rates.path"));
    if (w["columns"]) {
      r.CheckKeys(w["columns"], "dataset.rates.columns", {"wx", "wy", "wz", "t"});
      for (const auto& kv : w["columns"]) {
        const std::string k = r.Key(kv.first, "dataset.rates.columns");
        c->dataset.rates_columns[k] = r.String(kv.second, "dataset.rates.columns." + k);
      }
    }
  }
  c->dataset.axes = ReadAxes(r, n["axes"], "dataset.axes");
  if (const YAML::Node st = n["static"]) ReadStaticSection(r, st, &c->static_intervals);
}

}  // namespace

void ReadModelSection(const YamlReader& r, const YAML::Node& n, FitConfig* c) {
  if (!n.IsDefined()) r.Fail("model", "missing; expected model.plugin");
  r.CheckKeys(n, "model", {"plugin", "options", "temperature", "fixed", "allow_weak", "weak_limits"});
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
  if (const YAML::Node w = n["weak_limits"]) {
    r.CheckKeys(w, "model.weak_limits", {"scale", "bias", "nonlinear", "angle_deg"});
    WeakLimits& l = c->weak_limits;
    if (w["scale"]) l.scale = r.Double(w["scale"], "model.weak_limits.scale", 1e-12, 1e12);
    if (w["bias"]) l.bias = r.Double(w["bias"], "model.weak_limits.bias", 1e-12, 1e12);
    if (w["nonlinear"]) l.nonlinear = r.Double(w["nonlinear"], "model.weak_limits.nonlinear", 1e-12, 1e12);
    if (w["angle_deg"]) l.angle_deg = r.Double(w["angle_deg"], "model.weak_limits.angle_deg", 1e-12, 360);
  }
}

namespace {

void ReadSolverSection(const YamlReader& r, const YAML::Node& n, FitConfig* c) {
  c->solver.plugin = "gauss-newton";
  if (!n.IsDefined()) return;
  r.CheckKeys(n, "solver", {"plugin", "options", "bounds"});
  if (n["plugin"]) c->solver.plugin = r.String(n["plugin"], "solver.plugin");
  c->solver.options = r.OptionMap(n["options"], "solver.options");
  if (const YAML::Node b = n["bounds"]) {
    r.RequireMap(b, "solver.bounds");
    for (const auto& kv : b) {
      const std::string key = r.Key(kv.first, "solver.bounds"), path = "solver.bounds." + key;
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
  if (n["kind"]) FromString(r.Choice(n["kind"], "objective.kind", AllStrings<ObjectiveKind>()), &c->objective.kind);
  if (n["sigma"]) {
    r.CheckKeys(n["sigma"], "objective.sigma", {"gravity", "magnetic", "dip_deg"});
    if (n["sigma"]["dip_deg"]) {
      if (c->objective.kind != ObjectiveKind::kInvariant)
        r.Fail("objective.sigma.dip_deg", "only the invariant objective has a dip residual");
      c->objective.sigma_dip_deg = r.Double(n["sigma"]["dip_deg"], "objective.sigma.dip_deg", 1e-12, 90);
    }
    if (n["sigma"]["gravity"])
      c->objective.sigma_gravity = r.Double(n["sigma"]["gravity"], "objective.sigma.gravity", 1e-300, 1e300);
    if (n["sigma"]["magnetic"])
      c->objective.sigma_magnetic = r.Double(n["sigma"]["magnetic"], "objective.sigma.magnetic", 1e-300, 1e300);
  }
  if (const YAML::Node l = n["loss"]) {
    r.CheckKeys(l, "objective.loss", {"kind", "scale"});
    if (!l["kind"]) r.Fail("objective.loss.kind", "missing; expected huber, cauchy or none");
    FromString(r.Choice(l["kind"], "objective.loss.kind", AllStrings<LossKind>()), &c->objective.loss.kind);
    if (l["scale"]) c->objective.loss.scale = r.Double(l["scale"], "objective.loss.scale", 1e-6, 1e6);
  }
  if (n["estimate"]) {
    for (const auto& what : r.StringList(n["estimate"], "objective.estimate")) {
      const std::string w = r.Choice(YAML::Node(what), "objective.estimate", {"gravity", "field", "dip"});
      (w == "gravity" ? c->objective.estimate.gravity : w == "field" ? c->objective.estimate.field
                                                                     : c->objective.estimate.dip) = true;
    }
  }
}

void ReadEvaluationSection(const YamlReader& r, const YAML::Node& n, FitConfig* c) {
  if (!n.IsDefined()) return;
  r.CheckKeys(n, "evaluation", {"holdout", "min_inclination_deg", "max_normalised_residual"});
  if (n["min_inclination_deg"])
    c->min_inclination_deg = r.Double(n["min_inclination_deg"], "evaluation.min_inclination_deg", 0, 89);
  if (const YAML::Node m = n["max_normalised_residual"]) {
    if (m.IsScalar() && m.Scalar() == "none")
      c->max_normalised_residual = 0;
    else
      c->max_normalised_residual = r.Double(m, "evaluation.max_normalised_residual", 5, 1e12);
  }
  const YAML::Node h = n["holdout"];
  if (!h.IsDefined() || h.IsNull()) return;
  if (h.IsScalar()) {  // `holdout: none` switches it off (e.g. --set evaluation.holdout=none)
    if (h.Scalar() != "none")
      r.Fail("evaluation.holdout", "expected none or a map with one of every, fraction, stations; got '" + h.Scalar() + "'");
    return;
  }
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

namespace {

// A --set path as text, quoted or not (Python passes every value quoted
// as JSON): "..." with \" and \\ escapes, or '...' with ''. Not parsed as
// YAML here, where aliases would go unchecked.
std::string OverridePath(const std::string& value) {
  const char q = value.size() >= 2 ? value.front() : 0;
  if ((q != '"' && q != '\'') || value.back() != q) return value;
  std::string out;
  for (size_t i = 1; i + 1 < value.size(); ++i) {
    if (q == '"' && value[i] == '\\' && i + 2 < value.size()) ++i;
    else if (q == '\'' && value[i] == '\'' && i + 2 < value.size() && value[i + 1] == '\'') ++i;
    out += value[i];
  }
  return out;
}

// --set values of path keys are relative to the current directory: made
// absolute here, before the config's own folder could be applied to them.
std::vector<std::string> AbsoluteOverridePaths(const std::vector<std::string>& overrides) {
  std::vector<std::string> out;
  for (const auto& o : overrides) {
    const size_t eq = o.find('=');
    const std::string key = eq == std::string::npos ? o : o.substr(0, eq);
    if ((key == "dataset.path" || key == "dataset.rates.path" || key == "output.dir" || key == "certificate.toolcode" || key == "history.db") && eq + 1 < o.size())
      out.push_back(key + "=" + JsonWriter::Quote(AbsoluteNormalPath(OverridePath(o.substr(eq + 1)))));
    else
      out.push_back(o);
  }
  return out;
}

}  // namespace

std::string FitConfig::Where(const std::string& key) const {
  for (const std::string& o : overrides) {
    const std::string set = o.substr(0, o.find('='));
    if (key == set || key.rfind(set + ".", 0) == 0 || set.rfind(key + ".", 0) == 0) return "--set " + o + ": " + key;
  }
  return config_path + ": " + key;
}

bool FitConfig::IsValid(std::string* error) const {
  auto fail = [&](const std::string& key, const std::string& what) {
    if (error) *error = Where(key) + ": " + what;
    return false;
  };
  if (model.plugin.empty()) return fail("model.plugin", "missing");
  if (solver.plugin.empty()) return fail("solver.plugin", "missing");
  if (reference.has_gravity && !(reference.gravity > 0)) return fail("reference.gravity", "must be > 0");
  if (reference.has_field && !(reference.field_nT > 0)) return fail("reference.field_nT", "must be > 0");
  if (reference.has_dip && !(reference.dip_deg >= -90 && reference.dip_deg <= 90))
    return fail("reference.dip_deg", "expected [-90, 90]");
  if (!reference.has_gravity && !reference.has_field) return fail("reference", "expected gravity or field_nT");
  if (!(reference.declination_deg >= -180 && reference.declination_deg <= 180))
    return fail("reference.declination_deg", "expected [-180, 180]");
  if (temperature.order < 0 || temperature.order > 2) return fail("model.temperature.order", "expected 1 or 2");
  if (objective.kind == ObjectiveKind::kInvariant && strategy == Strategy::kStepwise)
    return fail("strategy", "stepwise fits each sensor against its reference component; the invariant objective has "
                            "none (use strategy: joint)");
  if (strategy == Strategy::kStepwise && objective.estimate.any())
    return fail("objective.estimate", "estimating the reference is available with strategy: joint only");
  if (strategy == Strategy::kStepwise && objective.loss.kind != LossKind::kNone)
    return fail("objective.loss", "robust losses are available with strategy: joint only");
  if (strategy == Strategy::kStepwise && !bounds.empty())
    return fail("solver.bounds", "bounds are available with strategy: joint only");
  if (!(objective.loss.scale > 0)) return fail("objective.loss.scale", "must be > 0");
  for (const auto& b : bounds)
    if (!(b.lower <= b.upper)) return fail("solver.bounds." + b.target, "expected lower <= upper");
  if (holdout.kind == HoldoutSpec::kEvery && holdout.every < 2) return fail("evaluation.holdout.every", "must be >= 2");
  if (holdout.kind == HoldoutSpec::kFraction && !(holdout.fraction > 0 && holdout.fraction <= 0.9))
    return fail("evaluation.holdout.fraction", "expected (0, 0.9]");
  if (!(min_inclination_deg >= 0 && min_inclination_deg <= 89))
    return fail("evaluation.min_inclination_deg", "expected [0, 89]");
  if (!(max_normalised_residual == 0 || max_normalised_residual >= 5))
    return fail("evaluation.max_normalised_residual", "expected none or at least 5 (clean data reach about 4)");
  const WeakLimits& w = weak_limits;
  if (!(w.scale > 0 && w.bias > 0 && w.nonlinear > 0 && w.angle_deg > 0))
    return fail("model.weak_limits", "every limit must be > 0");
  return true;
}

FitConfig LoadFitConfig(const std::string& path, const std::vector<std::string>& overrides) {
  YAML::Node root = YamlReader::LoadFile(path);
  YamlReader::ApplyOverrides(root, AbsoluteOverridePaths(overrides));
  return FitConfigFromYaml(root, path, overrides);
}

FitConfig FitConfigForDataset(const YAML::Node& parsed, const std::string& path,
                              const std::vector<std::string>& overrides, const std::string& dataset) {
  YAML::Node root = YAML::Clone(parsed);
  YamlReader::ApplyOverrides(root, AbsoluteOverridePaths(overrides));
  // A document or dataset section that is not a mapping is left for the reader to report.
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (root.IsMap() && (!root["dataset"] || root["dataset"].IsMap()))
    root["dataset"]["path"] = AbsoluteNormalPath(dataset);
  return FitConfigFromYaml(root, path);
}

namespace {
FitConfig ReadFitConfig(const YAML::Node& root, const std::string& path, const std::vector<std::string>& overrides);
}  // namespace

FitConfig FitConfigFromYaml(const YAML::Node& root, const std::string& path, const std::vector<std::string>& overrides) {
  return YamlReader::Guarded(path, [&] { return ReadFitConfig(root, path, overrides); });
}

namespace {

void ReadCertificateSection(const YamlReader& r, const YAML::Node& n, const std::string& path, FitConfig* c) {
  r.CheckKeys(n, "certificate", {"toolcode", "bound", "fraction", "location", "validation"});
  CertificateSpec& s = c->certificate;
  s.enabled = true;
  if (!n["toolcode"]) r.Fail("certificate.toolcode", "missing; expected a tool code file such as toolcodes/iscwsa-mwd-rev5.yaml");
  s.toolcode = ResolveRelativeTo(path, r.String(n["toolcode"], "certificate.toolcode"));
  if (n["bound"]) s.bound = r.Double(n["bound"], "certificate.bound", 0.5, 0.999999);
  if (n["fraction"]) {
    s.fraction = r.Double(n["fraction"], "certificate.fraction", 0, 100);
    if (!(s.fraction > 0)) r.FailAt(n["fraction"], "certificate.fraction", "must be > 0");
  }
  if (n["location"]) s.location = r.String(n["location"], "certificate.location");
  s.validation = ReadValidationSpec(r, n["validation"], "certificate.validation");
  if (s.validation.kind == ValidationKind::kNone)
    r.Fail("certificate.validation", "kind none leaves no station to judge the tool on; use holdout (the fit's "
                                     "evaluation.holdout) or a kind with folds, such as kfold");
}

FitConfig ReadFitConfig(const YAML::Node& root, const std::string& path, const std::vector<std::string>& overrides) {
  YamlReader r(path, overrides);
  r.CheckKeys(root, "", {"dataset", "reference", "model", "solver", "strategy", "objective", "evaluation", "output", "tool",
                         "certificate", "history"});
  FitConfig c;
  c.config_path = path;
  c.overrides = overrides;
  ReadDatasetSection(r, root["dataset"], path, &c);
  c.reference = ReadReference(r, root["reference"], "reference", false);
  ReadModelSection(r, root["model"], &c);
  ReadSolverSection(r, root["solver"], &c);
  if (root["strategy"]) FromString(r.Choice(root["strategy"], "strategy", AllStrings<Strategy>()), &c.strategy);
  ReadObjectiveSection(r, root["objective"], &c);
  ReadEvaluationSection(r, root["evaluation"], &c);
  c.tool = ReadTool(r, root["tool"], "tool");
  if (root["certificate"] && !root["certificate"].IsNull()) ReadCertificateSection(r, root["certificate"], path, &c);
  if (root["history"] && !root["history"].IsNull()) {
    r.CheckKeys(root["history"], "history", {"db"});
    if (root["history"]["db"]) c.history_db = ResolveRelativeTo(path, r.String(root["history"]["db"], "history.db"));
  }
  c.output_dir = ResolveRelativeTo(path, "out/" + c.model.plugin);
  if (root["output"]) {
    r.CheckKeys(root["output"], "output", {"dir"});
    if (root["output"]["dir"]) c.output_dir = ResolveRelativeTo(path, r.String(root["output"]["dir"], "output.dir"));
  }
  std::string error;
  if (!c.IsValid(&error)) throw ConfigError(error);
  return c;
}

}  // namespace
}  // namespace incal
