// Reading a benchmark suite (docs/bench.md).
#include "jobs/bench_config.h"

#include <algorithm>
#include <set>

#include "base/errors.h"
#include "fit/fit_config.h"
#include "io/paths.h"
#include "io/yaml_util.h"
#include "jobs/bench.h"

namespace incal {
namespace {

// Maps merge key by key; anything else replaces.
void Merge(YAML::Node into, const YAML::Node& from) {
  for (const auto& kv : from) {
    const std::string key = kv.first.as<std::string>();
    if (kv.second.IsMap() && into[key] && into[key].IsMap())
      Merge(into[key], kv.second);
    else
      into[key] = YAML::Clone(kv.second);
  }
}

}  // namespace

bool Enters(const BenchContestant& c, const BenchScenario& s) {
  auto has = [](const std::vector<std::string>& v, const std::string& x) { return std::find(v.begin(), v.end(), x) != v.end(); };
  return s.contestants.empty() || has(s.contestants, c.name) || has(c.scenarios, "all") || has(c.scenarios, s.name);
}

YAML::Node BenchFitNode(const BenchSuite& suite, const BenchScenario& scenario, const YAML::Node& contestant,
                        const YAML::Node& scenario_fit) {
  YAML::Node root;
  root["dataset"]["path"] = "(simulated by incal bench)";
  const ReferenceField& ref = scenario.simulation.reference;
  root["reference"]["gravity"] = ref.gravity;
  root["reference"]["field_nT"] = ref.field_nT;
  root["reference"]["dip_deg"] = ref.dip_deg;
  root["reference"]["declination_deg"] = ref.declination_deg;
  root["evaluation"]["holdout"]["fraction"] = suite.holdout_fraction;
  root["evaluation"]["holdout"]["seed"] = suite.seed;
  Merge(root, contestant);
  if (scenario_fit) Merge(root, scenario_fit);
  return root;
}

namespace {

void ReadContestants(const YamlReader& r, const YAML::Node& cs, BenchSuite* s) {
  if (!cs || !cs.IsSequence() || cs.size() == 0) r.Fail("contestants", "expected a list of {name, model, solver, ...}");
  std::set<std::string> names;
  for (size_t i = 0; i < cs.size(); ++i) {
    const std::string at = "contestants[" + std::to_string(i) + "]";
    r.CheckKeys(cs[i], at, {"name", "model", "solver", "strategy", "objective", "scenarios"});
    if (!cs[i]["name"]) r.Fail(at + ".name", "missing");
    BenchContestant c;
    c.name = r.String(cs[i]["name"], at + ".name");
    if (!names.insert(c.name).second) r.Fail(at + ".name", "'" + c.name + "' is used twice");
    if (cs[i]["scenarios"]) {
      if (cs[i]["scenarios"].IsScalar()) c.scenarios = {r.Choice(cs[i]["scenarios"], at + ".scenarios", {"all"})};
      else c.scenarios = r.StringList(cs[i]["scenarios"], at + ".scenarios");
    }
    c.fit = YAML::Clone(cs[i]);
    c.fit.remove("name");
    c.fit.remove("scenarios");
    s->contestants.push_back(c);
  }
}

// Scenario i (at "scenarios[i]"), its name added to *names; every
// contestant's config for it is checked now.
BenchScenario ReadScenario(const YamlReader& r, const YAML::Node& node, const std::string& at,
                           const std::string& path, const BenchSuite& s, std::set<std::string>* names) {
  r.CheckKeys(node, at, {"name", "description", "simulate", "fit", "baseline", "contestants", "start_perturbation"});
  BenchScenario sc;
  if (!node["name"]) r.Fail(at + ".name", "missing");
  sc.name = r.String(node["name"], at + ".name");
  if (!names->insert(sc.name).second) r.Fail(at + ".name", "'" + sc.name + "' is used twice");
  if (node["description"]) sc.description = r.String(node["description"], at + ".description");
  if (!node["simulate"]) r.Fail(at + ".simulate", "missing; expected a simulate config (as configs/simulate.yaml)");
  sc.simulation = SimulationConfigFromYaml(node["simulate"], path + " (" + at + ".simulate)");
  if (node["start_perturbation"])
    sc.start_perturbation = r.Double(node["start_perturbation"], at + ".start_perturbation", 0, 1);
  if (node["contestants"]) {
    sc.contestants = r.StringList(node["contestants"], at + ".contestants");
    for (const auto& n : sc.contestants) {
      const bool known = std::any_of(s.contestants.begin(), s.contestants.end(),
                                     [&](const BenchContestant& c) { return c.name == n; });
      if (!known) r.Fail(at + ".contestants", "no contestant named '" + n + "'");
    }
  }
  for (const char* part : {"fit", "baseline"}) {
    const YAML::Node settings = node[part];
    if (!settings) continue;
    r.RequireMap(settings, at + "." + part);
    for (const char* owned : {"dataset", "output"})
      if (settings[owned])
        r.Fail(at + "." + part + "." + owned, "the benchmark simulates each tool's data and writes its own "
                                              "outputs; a scenario cannot set " + std::string(owned) + ".*");
  }
  for (const auto& c : s.contestants) {
    if (!Enters(c, sc)) continue;
    FitConfigFromYaml(BenchFitNode(s, sc, c.fit, node["fit"]), path + " (" + at + " x contestant " + c.name + ")");
  }
  sc.fit = node["fit"] ? YAML::Clone(node["fit"]) : YAML::Node();
  sc.baseline = node["baseline"] ? YAML::Clone(node["baseline"]) : YAML::Node();
  return sc;
}

BenchSuite ReadBenchSuite(const YAML::Node& root, const std::string& path, const std::vector<std::string>& overrides) {
  YamlReader r(path, overrides);
  r.CheckKeys(root, "", {"tools", "quick_tools", "seed", "holdout_fraction", "scenarios", "contestants", "output"});
  BenchSuite s;
  s.path = path;
  if (root["tools"]) s.tools = static_cast<size_t>(r.Int(root["tools"], "tools", 2, 100000));
  if (root["quick_tools"]) s.quick_tools = static_cast<size_t>(r.Int(root["quick_tools"], "quick_tools", 2, 100000));
  if (root["seed"]) s.seed = static_cast<unsigned long>(r.Int(root["seed"], "seed", 0, 4294967295L));
  if (root["holdout_fraction"]) s.holdout_fraction = r.Double(root["holdout_fraction"], "holdout_fraction", 0.05, 0.5);
  s.output_dir = ResolveRelativeTo(path, "out/bench");
  if (const YAML::Node o = root["output"]) {
    r.CheckKeys(o, "output", {"dir"});
    if (o["dir"]) s.output_dir = ResolveRelativeTo(path, r.String(o["dir"], "output.dir"));
  }
  ReadContestants(r, root["contestants"], &s);
  const YAML::Node ss = root["scenarios"];
  if (!ss || !ss.IsSequence() || ss.size() == 0) r.Fail("scenarios", "expected a list of {name, simulate, ...}");
  std::set<std::string> scenario_names;
  for (size_t i = 0; i < ss.size(); ++i) {
    const std::string at = "scenarios[" + std::to_string(i) + "]";
    s.scenarios.push_back(ReadScenario(r, ss[i], at, path, s, &scenario_names));
  }
  for (const auto& c : s.contestants)
    for (const auto& n : c.scenarios)
      if (n != "all" && !scenario_names.count(n))
        r.Fail("contestants: " + c.name + ".scenarios", "no scenario named '" + n + "'");
  return s;
}

}  // namespace

BenchSuite LoadBenchSuite(const std::string& path, const std::vector<std::string>& overrides) {
  YAML::Node root = YamlReader::LoadFile(path);
  YamlReader::ApplyOverrides(root, overrides);
  return YamlReader::Guarded(path, [&] { return ReadBenchSuite(root, path, overrides); });
}

}  // namespace incal
