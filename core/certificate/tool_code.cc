#include "certificate/tool_code.h"

#include "base/errors.h"
#include "base/text_match.h"
#include "io/yaml_util.h"

namespace incal {
namespace {

ToolCode ReadToolCodeNode(const YAML::Node& root, const std::string& path) {
  YamlReader r(path);
  r.CheckKeys(root, "", {"name", "source", "terms"});
  ToolCode code;
  code.path = path;
  if (root["name"]) code.name = r.String(root["name"], "name");
  if (root["source"]) code.source = r.String(root["source"], "source");
  const YAML::Node terms = root["terms"];
  if (!terms || terms.IsNull()) r.Fail("terms", "missing; expected a map of sensor terms such as ABX: {sigma: 0.004}");
  r.RequireMap(terms, "terms");
  std::vector<std::string> names;
  for (const SensorTerm& t : AllSensorTerms()) names.push_back(t.name);
  std::vector<ToolCodeTerm> given(names.size());
  for (const auto& kv : terms) {
    const std::string key = r.Key(kv.first, "terms");
    const SensorTerm* term = FindSensorTerm(key);
    if (!term) {
      const std::string close = ClosestMatch(key, names);
      r.FailAt(kv.first, "terms." + key,
               "not a sensor term; expected one of ABX ABY ABZ ASX ASY ASZ MBX MBY MBZ MSX MSY MSZ MMX MMY MMZ" +
                   (close.empty() ? std::string() : "; did you mean '" + close + "'?"));
    }
    const std::string at = "terms." + key;
    r.CheckKeys(kv.second, at, {"sigma", "unit", "tolerance"});
    if (!kv.second["sigma"]) r.Fail(at + ".sigma", std::string("missing; expected the 1-sigma magnitude in ") + term->unit);
    ToolCodeTerm t;
    t.term = term;
    t.sigma = r.Double(kv.second["sigma"], at + ".sigma", -1e300, 1e300);
    if (!(t.sigma > 0)) r.FailAt(kv.second["sigma"], at + ".sigma", std::string("must be > 0 (") + term->unit + ")");
    if (kv.second["unit"]) r.Choice(kv.second["unit"], at + ".unit", {term->unit});
    if (kv.second["tolerance"]) {
      t.tolerance = r.Double(kv.second["tolerance"], at + ".tolerance", -1e300, 1e300);
      if (!(*t.tolerance > 0)) r.FailAt(kv.second["tolerance"], at + ".tolerance", "must be > 0");
    }
    given[static_cast<size_t>(term - AllSensorTerms().data())] = t;
    (term->triad == Triad::kGravity ? code.has_gravity : code.has_magnetic) = true;
  }
  for (size_t i = 0; i < given.size(); ++i) {
    const SensorTerm& term = AllSensorTerms()[i];
    if (!given[i].term && term.kind == TermKind::kMisalignment && code.has_magnetic) {
      given[i].term = &term;
      given[i].sigma = kDefaultMisalignmentDeg;
      given[i].defaulted = true;
    }
    if (given[i].term) code.terms.push_back(given[i]);
  }
  return code;
}

}  // namespace

const ToolCodeTerm* ToolCode::Find(const std::string& name) const {
  for (const ToolCodeTerm& t : terms)
    if (name == t.term->name) return &t;
  return nullptr;
}

ToolCode ReadToolCode(const std::string& path) {
  const YAML::Node root = YamlReader::LoadFile(path);
  return YamlReader::Guarded(path, [&] { return ReadToolCodeNode(root, path); });
}

ToolCode ToolCodeFromText(const std::string& yaml, const std::string& path) {
  const YAML::Node root = YamlReader::Parse(yaml, path);
  return YamlReader::Guarded(path, [&] { return ReadToolCodeNode(root, path); });
}

}  // namespace incal
