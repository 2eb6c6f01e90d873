#include "io/yaml_util.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include <yaml-cpp/eventhandler.h>

#include "base/errors.h"
#include "base/text_match.h"
#include "io/input_file.h"

namespace incal {
namespace {

std::string TypeName(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Map: return "a map";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Null: return "nothing";
    case YAML::NodeType::Scalar: return "'" + n.Scalar() + "'";
    default: return "an undefined value";
  }
}

}  // namespace

namespace {

// yaml-cpp keeps both entries of a duplicated key and lookups see the first:
// a silent "first wins" that hides edits. Refused, naming both lines.
void CheckDuplicateKeys(const YAML::Node& node, const std::string& path, const std::string& file) {
  if (node.IsSequence()) {
    for (size_t i = 0; i < node.size(); ++i) CheckDuplicateKeys(node[i], path + "[" + std::to_string(i) + "]", file);
    return;
  }
  if (!node.IsMap()) return;
  std::map<std::string, int> seen;  // key -> line
  for (const auto& kv : node) {
    const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "(complex key)";
    const int line = kv.first.Mark().line + 1;
    const std::string full = path.empty() ? key : path + "." + key;
    auto it = seen.find(key);
    if (it != seen.end())
      throw ConfigError(file + ":" + std::to_string(line) + ": " + full + ": duplicated key (first at line " +
                        std::to_string(it->second) + "); remove one of them");
    seen[key] = line;
    CheckDuplicateKeys(kv.second, full, file);
  }
}

// What aliases may do, checked on the parser's events before yaml-cpp builds
// the document: an alias inside its own anchor's node is a cycle (yaml-cpp
// builds a node that contains itself, and every reader recursing into it
// overflows its stack); and nested aliases can each multiply what they
// expand to (ten levels of ten: a 480-byte file of 10^10 nodes). So a cycle
// is refused, and aliases may add at most kMaxAliasNodes nodes to the
// document or nest it deeper than kMaxDepth.
class AliasLimits : public YAML::EventHandler {
 public:
  static constexpr uint64_t kMaxAliasNodes = 1000000;
  static constexpr size_t kMaxDepth = 100;

  explicit AliasLimits(std::string path) : path_(std::move(path)) {}

  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents_ > 1)
      Fail(mark, "a second YAML document starts here; an incal file is one document (a stray '---' or ',' ends the "
                 "first)");
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override { Leaf(mark, anchor); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor, const std::string&) override {
    Leaf(mark, anchor);
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    auto it = closed_.find(anchor);
    if (it == closed_.end())
      Fail(mark, "an alias inside the node its anchor names (a cycle: the node would contain itself)");
    aliased_ += it->second.nodes;
    Add(mark, it->second);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    Open(mark, anchor);
  }
  void OnSequenceEnd() override { Close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    Open(mark, anchor);
  }
  void OnMapEnd() override { Close(); }

 private:
  struct Size {
    uint64_t nodes = 1;  // with every alias expanded
    size_t height = 1;
  };
  struct Container {
    YAML::anchor_t anchor;
    Size size;
    YAML::Mark mark;
  };

  [[noreturn]] void Fail(const YAML::Mark& mark, const std::string& what) const {
    throw ConfigError(path_ + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1) + ": " + what);
  }
  void Add(const YAML::Mark& mark, const Size& child) {
    if (aliased_ > kMaxAliasNodes)
      Fail(mark, "aliases expand the document by more than " + std::to_string(kMaxAliasNodes) +
                     " nodes (an alias bomb?); write the values out or use fewer nested aliases");
    if (open_.size() + child.height > kMaxDepth)
      Fail(mark, "the document nests deeper than " + std::to_string(kMaxDepth) + " levels with its aliases expanded");
    if (open_.empty()) return;
    Size& parent = open_.back().size;
    parent.nodes += child.nodes;
    parent.height = std::max(parent.height, child.height + 1);
  }
  void Leaf(const YAML::Mark& mark, YAML::anchor_t anchor) {
    if (anchor) closed_[anchor] = Size();
    Add(mark, Size());
  }
  void Open(const YAML::Mark& mark, YAML::anchor_t anchor) { open_.push_back({anchor, Size(), mark}); }
  void Close() {
    const Container c = open_.back();
    open_.pop_back();
    if (c.anchor) closed_[c.anchor] = c.size;
    Add(c.mark, c.size);
  }

  std::string path_;
  std::vector<Container> open_;
  std::map<YAML::anchor_t, Size> closed_;  // an anchor's node once complete
  uint64_t aliased_ = 0;                   // nodes the aliases added
  int documents_ = 0;
};

void CheckAliases(const std::string& text, const std::string& path) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  AliasLimits limits(path);
  // Two calls, not a loop to the end: yaml-cpp 0.7 never consumes a flow
  // entry ',' outside a flow collection, and returns an empty document for
  // it forever. YAML::Load builds the first document only, so a second one
  // is refused rather than silently dropped.
  if (parser.HandleNextDocument(limits)) parser.HandleNextDocument(limits);
}

}  // namespace

YAML::Node YamlReader::LoadFile(const std::string& path) {
  return Parse(ReadInputFile(path, kMaxConfigBytes, "the YAML file", true), path);
}

YAML::Node YamlReader::Parse(const std::string& text, const std::string& path) {
  if (text.find('\0') != std::string::npos) throw ConfigError(path + ": a NUL byte; this is not a YAML text file");
  YAML::Node root;
  try {
    CheckAliases(text, path);
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(path + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                      ": YAML syntax error: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ": cannot read the YAML: " + e.what());
  }
  CheckDuplicateKeys(root, "", path);
  return root;
}

namespace {
void SetPath(YAML::Node node, const std::vector<std::string>& parts, size_t i, const YAML::Node& value,
             const std::string& full) {
  if (!node.IsMap() && !node.IsNull())
    throw ConfigError("--set " + full + ": '" + parts[i - 1] + "' is not a map in the config");
  if (i + 1 == parts.size()) {
    node[parts[i]] = value;
    return;
  }
  YAML::Node child = node[parts[i]];
  if (!child.IsDefined() || child.IsNull()) {
    node[parts[i]] = YAML::Node(YAML::NodeType::Map);
    child = node[parts[i]];
  }
  SetPath(child, parts, i + 1, value, full);
}
}  // namespace

void YamlReader::ApplyOverrides(YAML::Node& root, const std::vector<std::string>& overrides) {
  for (const auto& o : overrides) {
    const size_t eq = o.find('=');
    if (eq == std::string::npos || eq == 0)
      throw UsageError("--set " + o + ": expected KEY=VALUE, e.g. --set solver.plugin=gauss-newton");
    const std::string key = o.substr(0, eq);
    std::vector<std::string> parts;
    size_t start = 0;
    while (true) {
      size_t dot = key.find('.', start);
      parts.push_back(key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
      if (parts.back().empty()) throw UsageError("--set " + o + ": empty part in the key path");
      if (dot == std::string::npos) break;
      start = dot + 1;
    }
    YAML::Node value;
    try {
      CheckAliases(o.substr(eq + 1), "--set " + o);
      value = YAML::Load(o.substr(eq + 1));
    } catch (const YAML::Exception& e) {
      throw UsageError("--set " + o + ": the value is not valid YAML: " + e.msg);
    }
    if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
    SetPath(root, parts, 0, value, key);
  }
}

void YamlReader::Fail(const std::string& path, const std::string& what) const { FailAt(YAML::Node(), path, what); }

void YamlReader::FailAt(const YAML::Node& node, const std::string& path, const std::string& what) const {
  for (const std::string& o : overrides_) {
    const std::string key = o.substr(0, o.find('='));
    if (path == key || path.rfind(key + ".", 0) == 0 || path.rfind(key + "[", 0) == 0)
      throw ConfigError("--set " + o + ": " + path + ": " + what);
  }
  const int line = node.IsDefined() ? node.Mark().line : -1;
  throw ConfigError(file_ + (line >= 0 ? ":" + std::to_string(line + 1) : "") + ": " + path + ": " + what);
}

void YamlReader::ThrowGuardFailure(const std::string& file, const YAML::Exception& e) {
  throw ConfigError(file + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                     ": a value of an unexpected type: " + e.msg);
}

std::string YamlReader::Key(const YAML::Node& key, const std::string& path) const {
  if (!key.IsScalar())
    FailAt(key, path, "a key must be plain text; got " + TypeName(key));
  return key.Scalar();
}

void YamlReader::RequireMap(const YAML::Node& node, const std::string& path) const {
  if (!node.IsMap()) FailAt(node, path, "expected a map of keys; got " + TypeName(node));
}

void YamlReader::CheckKeys(const YAML::Node& node, const std::string& path,
                           const std::vector<std::string>& allowed) const {
  RequireMap(node, path.empty() ? "(top level)" : path);
  for (const auto& kv : node) {
    const std::string key = Key(kv.first, path.empty() ? "(top level)" : path);
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    const std::string full = path.empty() ? key : path + "." + key;
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    const std::string close = ClosestMatch(key, allowed);
    FailAt(kv.first, full, "unknown key" + (close.empty() ? "" : "; did you mean '" + close + "'?") + " (allowed: " + list + ")");
  }
}

double YamlReader::Double(const YAML::Node& node, const std::string& path, double min, double max) const {
  double v = 0;
  if (!node.IsScalar()) FailAt(node, path, "expected a number; got " + TypeName(node));
  try {
    v = node.as<double>();
  } catch (const YAML::Exception&) {
    FailAt(node, path, "expected a number; got " + TypeName(node));
  }
  if (!std::isfinite(v)) FailAt(node, path, "expected a finite number; got " + node.Scalar());
  if (v < min || v > max) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "expected a value in [%g, %g]; got %s", min, max, node.Scalar().c_str());
    FailAt(node, path, buf);
  }
  return v;
}

long YamlReader::Int(const YAML::Node& node, const std::string& path, long min, long max) const {
  long v = 0;
  if (!node.IsScalar()) FailAt(node, path, "expected a whole number; got " + TypeName(node));
  try {
    v = node.as<long>();
  } catch (const YAML::Exception&) {
    FailAt(node, path, "expected a whole number; got " + TypeName(node));
  }
  if (v < min || v > max)
    FailAt(node, path, "expected a whole number in [" + std::to_string(min) + ", " + std::to_string(max) + "]; got " +
                           node.Scalar());
  return v;
}

std::string YamlReader::String(const YAML::Node& node, const std::string& path) const {
  if (!node.IsScalar()) FailAt(node, path, "expected a text value; got " + TypeName(node));
  return node.Scalar();
}

std::string YamlReader::Choice(const YAML::Node& node, const std::string& path,
                               const std::vector<std::string>& allowed) const {
  const std::string v = String(node, path);
  if (std::find(allowed.begin(), allowed.end(), v) != allowed.end()) return v;
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
  const std::string close = ClosestMatch(v, allowed);
  FailAt(node, path, "expected one of " + list + "; got '" + v + "'" + (close.empty() ? "" : " (did you mean '" + close + "'?)"));
}

std::vector<std::string> YamlReader::StringList(const YAML::Node& node, const std::string& path) const {
  if (!node.IsSequence()) FailAt(node, path, "expected a list; got " + TypeName(node));
  std::vector<std::string> out;
  for (size_t i = 0; i < node.size(); ++i) out.push_back(String(node[i], path + "[" + std::to_string(i) + "]"));
  return out;
}

std::vector<double> YamlReader::DoubleList(const YAML::Node& node, const std::string& path) const {
  if (!node.IsSequence()) FailAt(node, path, "expected a list of numbers; got " + TypeName(node));
  std::vector<double> out;
  for (size_t i = 0; i < node.size(); ++i)
    out.push_back(Double(node[i], path + "[" + std::to_string(i) + "]", -1e300, 1e300));
  return out;
}

std::vector<std::pair<std::string, std::string>> YamlReader::OptionMap(const YAML::Node& node,
                                                                       const std::string& path) const {
  std::vector<std::pair<std::string, std::string>> out;
  if (!node.IsDefined() || node.IsNull()) return out;
  RequireMap(node, path);
  for (const auto& kv : node) {
    const std::string key = Key(kv.first, path);
    if (kv.second.IsScalar()) {
      out.emplace_back(key, kv.second.Scalar());
    } else if (kv.second.IsSequence()) {
      YAML::Emitter e;
      e << YAML::Flow << kv.second;
      out.emplace_back(key, e.c_str());
    } else {
      FailAt(kv.second, path + "." + key, "expected a value or a list; got " + TypeName(kv.second));
    }
  }
  return out;
}

}  // namespace incal
