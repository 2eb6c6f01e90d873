#include "outputs/coefficients_file.h"

#include <cctype>
#include <cmath>
#include <optional>

#include <yaml-cpp/yaml.h>

#include "base/errors.h"
#include "base/number_text.h"
#include "base/sha256.h"
#include "io/yaml_util.h"

namespace incal {
namespace {

// A string yaml-cpp writes as it is (no quotes, no escapes): a conservative
// subset (letters, digits and a few marks, starting with a letter, digit or
// underscore, in any context including a flow map) that is not one of
// YAML's null or boolean words.
bool Plain(const std::string& s) {
  if (s.empty() || s.back() == ' ') return false;
  const unsigned char first = static_cast<unsigned char>(s[0]);
  if (!std::isalnum(first) && first != '_') return false;
  for (unsigned char c : s)
    if (!std::isalnum(c) && c != '_' && c != ' ' && c != '.' && c != '/' && c != '(' && c != ')' && c != '+' &&
        c != '-')
      return false;
  // (yaml-cpp writes the one-letter y and n, axis names, as they are.)
  static const char* const kWords[] = {"yes",  "Yes",   "YES",   "no",  "No", "NO",  "true", "True", "TRUE",
                                       "false", "False", "FALSE", "on",  "On", "ON",  "off",  "Off",  "OFF",
                                       "null",  "Null",  "NULL"};
  for (const char* w : kWords)
    if (s == w) return false;
  return true;
}

// yaml-cpp's text for a double at precision 17 (printf's %.17g).
std::string Double17(double v) {
  char buf[64];  // FormatGeneral's room
  return std::string(buf, FormatGeneral(buf, v, 17));
}

}  // namespace

std::optional<std::string> CoefficientsFile::BodyWithoutEmitter() const {
  const CoefficientsFile& c = *this;
  bool ok = true;
  auto str = [&ok](const std::string& v) -> const std::string& {
    ok = ok && Plain(v);
    return v;
  };
  auto num = [&ok](double v) {
    ok = ok && std::isfinite(v);
    return Double17(v);
  };
  std::string y = "# incal calibration coefficients\nformat_version: " + std::to_string(CoefficientsFile::kFormatVersion);
  y.reserve(4096);
  y += "\nincal_version: " + str(c.incal_version) + "\nstatus: " + str(c.status) + "\n";
  if (!c.tool.empty()) {
    y += "tool:\n";
    ToolMetadata copy = c.tool;
    for (const auto& k : copy.Fields())
      if (!k.second->empty()) y += std::string("  ") + k.first + ": " + str(*k.second) + "\n";
  }
  y += "model:\n  plugin: " + str(c.model_plugin) + "\n  options:\n";
  if (c.model_options.empty()) y += "    {}\n";
  for (const auto& o : c.model_options) y += "    " + str(o.first) + ": " + str(o.second) + "\n";
  if (c.temperature.order > 0)
    y += "  temperature: {order: " + std::to_string(c.temperature.order) +
         ", reference_c: " + num(c.temperature.reference_c) + "}\n";
  if (!c.triads.empty()) {
    y += "  triads: [";
    for (size_t i = 0; i < c.triads.size(); ++i) y += (i ? ", " : "") + str(c.triads[i]);
    y += "]\n";
  }
  y += "constants:\n";
  if (c.constants.empty()) y += "  {}\n";
  for (const auto& k : c.constants) y += "  " + str(k.first) + ": " + num(k.second) + "\n";
  // Only what the fit's config gave (a single-triad fit needs only its own).
  y += "reference:\n";
  if (c.reference.has_gravity) y += "  gravity: " + num(c.reference.gravity) + "\n";
  if (c.reference.has_field) y += "  field_nT: " + num(c.reference.field_nT) + "\n";
  if (c.reference.has_dip) y += "  dip_deg: " + num(c.reference.dip_deg) + "\n";
  y += "  declination_deg: " + num(c.reference.declination_deg) + "\ninput:\n  axes: [";
  const std::vector<std::string> axes = c.axes.Entries();
  for (size_t i = 0; i < axes.size(); ++i) y += (i ? ", " : "") + str(axes[i]);
  y += "]\n  columns:\n";
  if (c.columns.empty()) y += "    {}\n";
  for (const auto& k : c.columns) y += "    " + str(k.first) + ": " + str(k.second) + "\n";
  y += "  min_inclination_deg: " + num(c.min_inclination_deg) + "\nparameters:\n";
  if (c.parameters.empty()) return std::nullopt;
  for (const auto& p : c.parameters) {
    y += "  - {name: " + str(p.name) + ", value: " + num(p.value) + ", sigma: " + (p.sigma ? num(*p.sigma) : "~");
    if (!p.kind.empty()) y += ", kind: " + str(p.kind);
    if (!p.unit.empty()) y += ", unit: " + str(p.unit);
    y += "}\n";
  }
  if (!ok) return std::nullopt;
  return y;
}

std::string CoefficientsFile::Body() const {
  if (std::optional<std::string> fast = BodyWithoutEmitter()) return *fast;
  return BodyByEmitter();
}

std::string CoefficientsFile::WithChecksum(const std::string& body) {
  return body + "values_sha256: " + Sha256Hex(body) + "\n";
}

std::string CoefficientsFile::ValuesSha256() const { return Sha256Hex(Body()); }

std::string CoefficientsFile::ToYaml() const { return WithChecksum(Body()); }

std::string CoefficientsFile::ToYamlByEmitter() const { return WithChecksum(BodyByEmitter()); }

std::optional<std::string> CoefficientsFile::ToYamlWithoutEmitter() const {
  std::optional<std::string> body = BodyWithoutEmitter();
  if (!body) return std::nullopt;
  return WithChecksum(*body);
}

std::string CoefficientsFile::BodyByEmitter() const {
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << YAML::Comment("incal calibration coefficients") << YAML::BeginMap;
  e << YAML::Key << "format_version" << YAML::Value << kFormatVersion;
  e << YAML::Key << "incal_version" << YAML::Value << incal_version;
  e << YAML::Key << "status" << YAML::Value << status;
  if (!tool.empty()) {
    e << YAML::Key << "tool" << YAML::Value << YAML::BeginMap;
    ToolMetadata copy = tool;
    for (const auto& k : copy.Fields())
      if (!k.second->empty()) e << YAML::Key << k.first << YAML::Value << *k.second;
    e << YAML::EndMap;
  }
  e << YAML::Key << "model" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "plugin" << YAML::Value << model_plugin;
  e << YAML::Key << "options" << YAML::Value << YAML::BeginMap;
  for (const auto& o : model_options) e << YAML::Key << o.first << YAML::Value << o.second;
  e << YAML::EndMap;
  if (temperature.order > 0)
    e << YAML::Key << "temperature" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "order"
      << YAML::Value << temperature.order << YAML::Key << "reference_c" << YAML::Value << temperature.reference_c
      << YAML::EndMap;
  if (!triads.empty()) e << YAML::Key << "triads" << YAML::Value << YAML::Flow << triads;
  e << YAML::EndMap;
  e << YAML::Key << "constants" << YAML::Value << YAML::BeginMap;
  for (const auto& c : constants) e << YAML::Key << c.first << YAML::Value << c.second;
  e << YAML::EndMap;
  e << YAML::Key << "reference" << YAML::Value << YAML::BeginMap;
  if (reference.has_gravity) e << YAML::Key << "gravity" << YAML::Value << reference.gravity;
  if (reference.has_field) e << YAML::Key << "field_nT" << YAML::Value << reference.field_nT;
  if (reference.has_dip) e << YAML::Key << "dip_deg" << YAML::Value << reference.dip_deg;
  e << YAML::Key << "declination_deg" << YAML::Value << reference.declination_deg;
  e << YAML::EndMap;
  e << YAML::Key << "input" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "axes" << YAML::Value << YAML::Flow << axes.Entries();
  e << YAML::Key << "columns" << YAML::Value << YAML::BeginMap;
  for (const auto& c : columns) e << YAML::Key << c.first << YAML::Value << c.second;
  e << YAML::EndMap;
  e << YAML::Key << "min_inclination_deg" << YAML::Value << min_inclination_deg;
  e << YAML::EndMap;
  e << YAML::Key << "parameters" << YAML::Value << YAML::BeginSeq;
  for (const auto& p : parameters) {
    e << YAML::Flow << YAML::BeginMap;
    e << YAML::Key << "name" << YAML::Value << p.name;
    e << YAML::Key << "value" << YAML::Value << p.value;
    e << YAML::Key << "sigma" << YAML::Value;
    if (p.sigma)
      e << *p.sigma;
    else
      e << YAML::Null;
    if (!p.kind.empty()) e << YAML::Key << "kind" << YAML::Value << p.kind;
    if (!p.unit.empty()) e << YAML::Key << "unit" << YAML::Value << p.unit;
    e << YAML::EndMap;
  }
  e << YAML::EndSeq << YAML::EndMap;
  return std::string(e.c_str()) + "\n";
}

CoefficientsFile CoefficientsFile::Read(const std::string& path) {
  return FromYaml(YamlReader::LoadFile(path), path);
}

CoefficientsFile CoefficientsFile::FromYaml(const YAML::Node& root, const std::string& path) {
  return YamlReader::Guarded(path, [&] { return ReadChecked(root, path); });
}

namespace {

void ReadModelSection(YamlReader& r, const YAML::Node& model, CoefficientsFile* c) {
  if (!model) r.Fail("model", "missing");
  r.CheckKeys(model, "model", {"plugin", "options", "temperature", "triads"});
  if (model["triads"]) {
    for (const auto& t : r.StringList(model["triads"], "model.triads"))
      c->triads.push_back(r.Choice(YAML::Node(t), "model.triads", {"gravity", "magnetic", "rate"}));
    if (c->triads.empty()) r.Fail("model.triads", "expected gravity, magnetic, rate or several");
  }
  if (const YAML::Node t = model["temperature"]) {
    r.CheckKeys(t, "model.temperature", {"order", "reference_c"});
    c->temperature.order = static_cast<int>(r.Int(t["order"], "model.temperature.order", 1, 2));
    c->temperature.reference_c = r.Double(t["reference_c"], "model.temperature.reference_c", -273.15, 1000);
  }
  if (!model["plugin"]) r.Fail("model.plugin", "missing");
  c->model_plugin = r.String(model["plugin"], "model.plugin");
  c->model_options = r.OptionMap(model["options"], "model.options");
}

void ReadInputSection(YamlReader& r, const YAML::Node& in, CoefficientsFile* c) {
  r.CheckKeys(in, "input", {"axes", "columns", "min_inclination_deg"});
  c->axes = ReadAxes(r, in["axes"], "input.axes");
  if (in["columns"] && !in["columns"].IsNull()) {
    r.RequireMap(in["columns"], "input.columns");
    for (const auto& kv : in["columns"]) {
      const std::string k = r.Key(kv.first, "input.columns");
      c->columns[k] = r.String(kv.second, "input.columns." + k);
    }
  }
  if (in["min_inclination_deg"])
    c->min_inclination_deg = r.Double(in["min_inclination_deg"], "input.min_inclination_deg", 0, 89);
}

void ReadParameters(YamlReader& r, const YAML::Node& ps, CoefficientsFile* c) {
  if (!ps || !ps.IsSequence()) r.Fail("parameters", "missing; expected a list of {name, value, sigma}");
  for (size_t i = 0; i < ps.size(); ++i) {
    const std::string at = "parameters[" + std::to_string(i) + "]";
    r.CheckKeys(ps[i], at, {"name", "value", "sigma", "kind", "unit"});
    if (!ps[i]["name"] || !ps[i]["value"]) r.Fail(at, "expected name and value");
    CoefficientsFile::Parameter p;
    p.name = r.String(ps[i]["name"], at + ".name");
    p.value = r.Double(ps[i]["value"], at + ".value", -1e300, 1e300);
    if (ps[i]["sigma"] && !ps[i]["sigma"].IsNull()) p.sigma = r.Double(ps[i]["sigma"], at + ".sigma", 0, 1e300);
    if (ps[i]["kind"]) p.kind = r.String(ps[i]["kind"], at + ".kind");
    if (ps[i]["unit"]) p.unit = r.String(ps[i]["unit"], at + ".unit");
    c->parameters.push_back(p);
  }
}

}  // namespace

CoefficientsFile CoefficientsFile::ReadChecked(const YAML::Node& root, const std::string& path) {
  YamlReader r(path);
  r.CheckKeys(root, "", {"format_version", "incal_version", "status", "tool", "model", "constants", "reference", "input",
                         "parameters", "values_sha256"});
  CoefficientsFile c;
  if (!root["format_version"]) r.Fail("format_version", "missing; is this an incal coefficients file?");
  const long v = r.Int(root["format_version"], "format_version", 0, 1000000);
  if (v < 1 || v > kFormatVersion)
    r.Fail("format_version", "this incal reads versions 1 to " + std::to_string(kFormatVersion) + "; got " +
                                 std::to_string(v));
  c.format_version = static_cast<int>(v);
  if (root["values_sha256"]) c.values_sha256 = r.String(root["values_sha256"], "values_sha256");
  if (root["incal_version"]) c.incal_version = r.String(root["incal_version"], "incal_version");
  if (root["status"]) c.status = r.String(root["status"], "status");
  c.tool = ReadTool(r, root["tool"], "tool");
  ReadModelSection(r, root["model"], &c);
  if (root["constants"] && !root["constants"].IsNull()) {
    r.RequireMap(root["constants"], "constants");
    for (const auto& kv : root["constants"]) {
      const std::string k = r.Key(kv.first, "constants");
      c.constants.emplace_back(k, r.Double(kv.second, "constants." + k, -1e300, 1e300));
    }
  }
  c.reference = ReadReference(r, root["reference"], "reference", false);
  if (root["input"]) ReadInputSection(r, root["input"], &c);
  ReadParameters(r, root["parameters"], &c);
  return c;
}

}  // namespace incal
