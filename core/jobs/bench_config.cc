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

BenchSuite LoadBenchSuite(const std::string& path, const std::vector<std::string>& overrides) {
  YAML::Node root = YamlReader::LoadFile(path);
  YamlReader::ApplyOverrides(root, overrides);
  return YamlReader::Guarded(path, [&] {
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
    const YAML::Node cs = root["contestants"];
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
      s.contestants.push_back(c);
    }
    const YAML::Node ss = root["scenarios"];
    if (!ss || !ss.IsSequence() || ss.size() == 0) r.Fail("scenarios", "expected a list of {name, simulate, ...}");
    std::set<std::string> scenario_names;
    for (size_t i = 0; i < ss.size(); ++i) {
      const std::string at = "scenarios[" + std::to_string(i) + "]";
      r.CheckKeys(ss[i], at, {"name", "description", "simulate", "fit", "baseline", "contestants", "start_perturbation"});
      BenchScenario sc;
      if (!ss[i]["name"]) r.Fail(at + ".name", "missing");
      sc.name = r.String(ss[i]["name"], at + ".name");
      if (!scenario_names.insert(sc.name).second) r.Fail(at + ".name", "'" + sc.name + "' is used twice");
      if (ss[i]["description"]) sc.description = r.String(ss[i]["description"], at + ".description");
      if (!ss[i]["simulate"]) r.Fail(at + ".simulate", "missing; expected a simulate config (as configs/simulate.yaml)");
      sc.simulation = SimulationConfigFromYaml(ss[i]["simulate"], path + " (" + at + ".simulate)");
      if (ss[i]["start_perturbation"])
        sc.start_perturbation = r.Double(ss[i]["start_perturbation"], at + ".start_perturbation", 0, 1);
      if (ss[i]["contestants"]) {
        sc.contestants = r.StringList(ss[i]["contestants"], at + ".contestants");
        for (const auto& n : sc.contestants)
          if (!names.count(n)) r.Fail(at + ".contestants", "no contestant named '" + n + "'");
      }
      for (const char* part : {"fit", "baseline"}) {
        const YAML::Node settings = ss[i][part];
        if (!settings) continue;
        r.RequireMap(settings, at + "." + part);
        for (const char* owned : {"dataset", "output"})
          if (settings[owned])
            r.Fail(at + "." + part + "." + owned, "the benchmark simulates each tool's data and writes its own "
                                                  "outputs; a scenario cannot set " + std::string(owned) + ".*");
      }
      // Every contestant's config for this scenario is checked now.
      for (const auto& c : s.contestants) {
        if (!Enters(c, sc)) continue;
        FitConfigFromYaml(BenchFitNode(s, sc, c.fit, ss[i]["fit"]), path + " (" + at + " x contestant " + c.name + ")");
      }
      sc.fit = ss[i]["fit"] ? YAML::Clone(ss[i]["fit"]) : YAML::Node();
      sc.baseline = ss[i]["baseline"] ? YAML::Clone(ss[i]["baseline"]) : YAML::Node();
      s.scenarios.push_back(sc);
    }
    for (const auto& c : s.contestants)
      for (const auto& n : c.scenarios)
        if (n != "all" && !scenario_names.count(n))
          r.Fail("contestants: " + c.name + ".scenarios", "no scenario named '" + n + "'");
    return s;
  });
}

}  // namespace incal
