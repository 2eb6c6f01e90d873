// Reading a compare config: the base fit config, and each variant as the
// base with its settings merged in (docs/compare.md, "Config").
#include "jobs/compare_config.h"

#include <algorithm>
#include <filesystem>
#include <set>

#include "base/errors.h"
#include "data/dataset.h"
#include "io/paths.h"
#include "io/yaml_util.h"
#include "jobs/compare.h"

namespace incal {
namespace {

std::vector<std::string> SplitKey(const std::string& key) {
  std::vector<std::string> parts;
  size_t start = 0;
  while (true) {
    const size_t dot = key.find('.', start);
    parts.push_back(key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return parts;
}

// `model: ceres-lm` and `solver: ipopt` are short for {plugin: NAME}.
YAML::Node Expand(const std::string& leaf, const YAML::Node& value) {
  if ((leaf == "model" || leaf == "solver") && value.IsScalar()) {
    YAML::Node m(YAML::NodeType::Map);
    m["plugin"] = value.Scalar();
    return m;
  }
  return YAML::Clone(value);
}

// Merges value into the map `target` key by key. A map that names another
// plugin drops the base's options: they belong to the old plugin.
void MergeInto(YAML::Node target, const YAML::Node& value) {
  if (value["plugin"] && target["plugin"] && target["plugin"].IsScalar() && value["plugin"].IsScalar() &&
      target["plugin"].Scalar() != value["plugin"].Scalar())
    target.remove("options");
  for (const auto& kv : value) {
    const std::string k = kv.first.Scalar();
    YAML::Node existing = target[k];
    if (existing.IsDefined() && existing.IsMap() && kv.second.IsMap())
      MergeInto(existing, kv.second);
    else
      target[k] = YAML::Clone(kv.second);
  }
}

void SetOne(YAML::Node root, const std::string& key, const YAML::Node& raw) {
  const std::vector<std::string> parts = SplitKey(key);
  YAML::Node node = root;
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node child = node[parts[i]];
    if (!child.IsDefined() || !child.IsMap()) {
      node[parts[i]] = YAML::Node(YAML::NodeType::Map);
      child = node[parts[i]];
    }
    node.reset(child);  // reset, not =: assigning one yaml-cpp node to another aliases them
  }
  const YAML::Node value = Expand(parts.back(), raw);
  YAML::Node existing = node[parts.back()];
  if (existing.IsDefined() && existing.IsMap() && value.IsMap())
    MergeInto(existing, value);
  else
    node[parts.back()] = value;
}

std::string Label(const YAML::Node& v) {
  if (v.IsScalar()) return v.Scalar();
  if (v.IsMap() && v["plugin"] && v["plugin"].IsScalar()) {
    std::string s = v["plugin"].Scalar();
    if (v["options"] && v["options"].IsMap() && v["options"].size()) {
      s += "(";
      bool first = true;
      for (const auto& kv : v["options"]) {
        YAML::Emitter e;
        e << YAML::Flow << kv.second;
        s += (first ? "" : ",") + kv.first.Scalar() + "=" + e.c_str();
        first = false;
      }
      s += ")";
    }
    return s;
  }
  YAML::Emitter e;
  e << YAML::Flow << v;
  return e.c_str();
}

std::string SettingsText(const std::vector<std::pair<std::string, YAML::Node>>& set) {
  std::string s;
  for (const auto& kv : set) {
    YAML::Emitter e;
    e << YAML::Flow << kv.second;
    s += (s.empty() ? "" : ", ") + kv.first + "=" + e.c_str();
  }
  return s.empty() ? "(the base config)" : s;
}

// Keys a variant may not set: the datasets, outputs and validation
// stations are the comparison's.
void CheckSettable(const YamlReader& r, const std::string& key, const YAML::Node& value, const std::string& path) {
  const std::string top = key.substr(0, key.find('.'));
  if (top == "dataset" || top == "output")
    r.Fail(path + "." + key, "a variant cannot set " + top + ".*; list datasets under `datasets:` and the "
                                                            "output directory under `output.dir`");
  const bool holdout = key == "evaluation.holdout" || key.rfind("evaluation.holdout.", 0) == 0 ||
                       (key == "evaluation" && value.IsMap() && value["holdout"]);
  if (holdout)
    r.Fail(path + "." + key, "a variant cannot set evaluation.holdout: every variant is validated on the same "
                             "stations, those the compare config's `validation:` holds out (kind holdout: the "
                             "base's evaluation.holdout)");
}

CompareVariant MakeVariant(const YAML::Node& base_root, const std::string& base_path, const std::string& name,
                           const std::vector<std::pair<std::string, YAML::Node>>& set) {
  CompareVariant v;
  v.name = name;
  v.settings = SettingsText(set);
  YAML::Node root = YAML::Clone(base_root);
  for (const auto& kv : set) SetOne(root, kv.first, kv.second);
  try {
    v.config = FitConfigFromYaml(root, base_path);
  } catch (const Error& e) {
    v.error = std::string(e.what()) + " (in variant '" + name + "': " + v.settings + ")";
  }
  return v;
}

CoverageLimits ReadCoverage(const YamlReader& r, const YAML::Node& n, const std::string& path) {
  CoverageLimits c;
  if (!n.IsDefined() || n.IsNull()) return c;
  r.CheckKeys(n, "coverage", {"inclination_deg", "toolface_deg", "azimuth_deg", "input_margin", "schedule", "qc"});
  if (n["inclination_deg"]) c.inclination_deg = r.Double(n["inclination_deg"], "coverage.inclination_deg", 0, 180);
  if (n["toolface_deg"]) c.toolface_deg = r.Double(n["toolface_deg"], "coverage.toolface_deg", 0, 180);
  if (n["azimuth_deg"]) c.azimuth_deg = r.Double(n["azimuth_deg"], "coverage.azimuth_deg", 0, 180);
  if (n["input_margin"]) c.input_margin = r.Double(n["input_margin"], "coverage.input_margin", 0, 10);
  if (const YAML::Node q = n["qc"]) {
    r.CheckKeys(q, "coverage.qc", {"gravity", "field", "dip_deg"});
    if (q["gravity"]) c.qc_gravity = r.Double(q["gravity"], "coverage.qc.gravity", 0, 1);
    if (q["field"]) c.qc_field = r.Double(q["field"], "coverage.qc.field", 0, 1);
    if (q["dip_deg"]) c.qc_dip_deg = r.Double(q["dip_deg"], "coverage.qc.dip_deg", 0, 90);
  }
  if (n["schedule"]) {
    DatasetSpec spec;
    spec.path = ResolveRelativeTo(path, r.String(n["schedule"], "coverage.schedule"));
    c.schedule_path = spec.path;
    DatasetRequirements need;
    need.angles = true;
    c.schedule = ReadDataset(spec, need).angles;
  }
  return c;
}

// Variants must have names of their own.
class VariantList {
 public:
  VariantList(const YamlReader& r, std::vector<CompareVariant>* variants) : r_(r), variants_(variants) {}
  void Add(CompareVariant v, const std::string& where) {
    if (!names_.insert(v.name).second) r_.Fail(where, "a second variant named '" + v.name + "'; names must differ");
    variants_->push_back(std::move(v));
  }

 private:
  const YamlReader& r_;  // the caller's, alive while variants are added
  std::vector<CompareVariant>* variants_;
  std::set<std::string> names_;
};

void ReadVariants(const YamlReader& r, const YAML::Node& vs, const YAML::Node& base_root, const std::string& base_path,
                  VariantList* list) {
  if (!vs.IsSequence()) r.Fail("variants", "expected a list of {name: ..., set: {...}}");
  for (size_t i = 0; i < vs.size(); ++i) {
    const std::string where = "variants[" + std::to_string(i) + "]";
    r.CheckKeys(vs[i], where, {"name", "set"});
    if (!vs[i]["name"]) r.Fail(where + ".name", "missing");
    const std::string name = r.String(vs[i]["name"], where + ".name");
    if (name.empty()) r.Fail(where + ".name", "empty");
    std::vector<std::pair<std::string, YAML::Node>> set;
    if (const YAML::Node s = vs[i]["set"]; s && !s.IsNull()) {
      r.RequireMap(s, where + ".set");
      for (const auto& kv : s) {
        const std::string key = r.Key(kv.first, where + ".set");
        CheckSettable(r, key, kv.second, where + ".set");
        set.emplace_back(key, kv.second);
      }
    }
    list->Add(MakeVariant(base_root, base_path, name, set), where + ".name");
  }
}

// Every combination of the grid's values, the last key varying fastest.
void ReadGrid(const YamlReader& r, const YAML::Node& g, const YAML::Node& base_root, const std::string& base_path,
              VariantList* list) {
  r.RequireMap(g, "grid");
  std::vector<std::pair<std::string, std::vector<YAML::Node>>> axes;
  size_t total = 1;
  for (const auto& kv : g) {
    const std::string key = r.Key(kv.first, "grid");
    if (!kv.second.IsSequence() || kv.second.size() == 0) r.Fail("grid." + key, "expected a non-empty list of values");
    for (const auto& value : kv.second) CheckSettable(r, key, value, "grid");
    std::vector<YAML::Node> values(kv.second.begin(), kv.second.end());
    total *= values.size();
    if (total > 10000) r.Fail("grid", "more than 10000 combinations");
    axes.emplace_back(key, values);
  }
  for (size_t i = 0; i < total; ++i) {
    std::vector<std::pair<std::string, YAML::Node>> set;
    std::string name;
    size_t rest = i;
    for (auto a = axes.rbegin(); a != axes.rend(); ++a) {
      const YAML::Node& v = a->second[rest % a->second.size()];
      rest /= a->second.size();
      set.emplace(set.begin(), a->first, v);
    }
    for (const auto& kv : set) name += (name.empty() ? "" : "/") + Label(kv.second);
    list->Add(MakeVariant(base_root, base_path, name, set), "grid");
  }
}

CompareConfig ReadCompareConfig(const YAML::Node& root, const std::string& path,
                                const std::vector<std::string>& overrides) {
  YamlReader r(path, overrides);
  r.CheckKeys(root, "",
              {"base", "datasets", "variants", "grid", "validation", "coverage", "rank_by", "significance", "output"});
  CompareConfig c;
  c.path = path;
  if (!root["base"]) r.Fail("base", "missing; expected the fit config the variants start from");
  c.base_path = ResolveRelativeTo(path, r.String(root["base"], "base"));
  const YAML::Node base_root = YamlReader::LoadFile(c.base_path);
  c.base = FitConfigFromYaml(base_root, c.base_path);
  if (root["datasets"]) {
    for (const auto& d : r.StringList(root["datasets"], "datasets")) c.datasets.push_back(ResolveRelativeTo(path, d));
    if (c.datasets.empty()) r.Fail("datasets", "an empty list; leave it out to use the base config's dataset");
  } else {
    c.datasets.push_back(c.base.dataset.path);
  }
  VariantList variants(r, &c.variants);
  if (const YAML::Node vs = root["variants"]) ReadVariants(r, vs, base_root, c.base_path, &variants);
  if (const YAML::Node g = root["grid"]) ReadGrid(r, g, base_root, c.base_path, &variants);
  if (c.variants.empty()) r.Fail("variants", "missing; expected variants, a grid, or both");
  c.validation = ReadValidationSpec(r, root["validation"], "validation");
  if (c.validation.kind == ValidationKind::kHoldout && c.base.holdout.kind == HoldoutSpec::kNone)
    r.Fail("validation", "kind holdout (the default) uses the base config's evaluation.holdout, which is none; "
                         "choose another kind, e.g. {kind: kfold, k: 5}");
  c.coverage = ReadCoverage(r, root["coverage"], path);
  c.rank_by = c.validation.kind == ValidationKind::kNone ? RankColumn::kBic : RankColumn::kValRmsAzi;
  if (root["rank_by"]) FromString(r.Choice(root["rank_by"], "rank_by", AllStrings<RankColumn>()), &c.rank_by);
  if (const YAML::Node s = root["significance"]) {
    r.CheckKeys(s, "significance", {"resamples", "seed", "level", "negligible_deg"});
    SignificanceSpec& g = c.significance;
    if (s["resamples"]) {
      g.resamples = r.Int(s["resamples"], "significance.resamples", 0, 1000000);
      if (g.resamples != 0 && g.resamples < 100)
        r.Fail("significance.resamples", "expected 0 (no bootstrap) or 100 to 1000000, got " + std::to_string(g.resamples) +
                                             ": fewer resamples cannot place a 95% interval");
    }
    if (s["seed"]) g.seed = static_cast<unsigned long>(r.Int(s["seed"], "significance.seed", 0, 4294967295L));
    if (s["level"]) g.level = r.Double(s["level"], "significance.level", 0.5, 0.999);
    if (s["negligible_deg"]) g.negligible_deg = r.Double(s["negligible_deg"], "significance.negligible_deg", 0, 1);
  }
  c.output_dir = ResolveRelativeTo(path, "out/compare");
  if (root["output"]) {
    r.CheckKeys(root["output"], "output", {"dir"});
    if (root["output"]["dir"]) c.output_dir = ResolveRelativeTo(path, r.String(root["output"]["dir"], "output.dir"));
  }
  return c;
}

}  // namespace

CompareConfig LoadCompareConfig(const std::string& path, const std::vector<std::string>& overrides) {
  YAML::Node root = YamlReader::LoadFile(path);
  YamlReader::ApplyOverrides(root, overrides);
  return YamlReader::Guarded(path, [&] { return ReadCompareConfig(root, path, overrides); });
}

}  // namespace incal
