// Strict YAML reading: every map is checked against its allowed keys (an
// unknown key names its path and suggests the closest allowed one), every
// value against its type and range. Errors are ConfigErrors naming
// `file: key.path`.
#ifndef INCAL_YAML_UTIL_H_
#define INCAL_YAML_UTIL_H_

#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace incal {

class YamlReader {
 public:
  // `overrides`: the `--set KEY=VALUE` strings applied to the document; an
  // error at or below an overridden key names that --set, not the file.
  explicit YamlReader(std::string file, std::vector<std::string> overrides = {})
      : file_(std::move(file)), overrides_(std::move(overrides)) {}

  // Loads a file (bounded, regular files only); a parse error names the
  // line and column; a duplicated key names both lines.
  static YAML::Node LoadFile(const std::string& path);
  // The same from text in memory; `path` names it in messages.
  static YAML::Node Parse(const std::string& text, const std::string& path);
  // Applies `a.b.c=value` overrides (value parsed as YAML) to root.
  static void ApplyOverrides(YAML::Node& root, const std::vector<std::string>& overrides);

  // Throws unless node is a map whose keys are all in allowed.
  void CheckKeys(const YAML::Node& node, const std::string& path, const std::vector<std::string>& allowed) const;
  void RequireMap(const YAML::Node& node, const std::string& path) const;
  // A map key as text; a key that is a list or a map is refused.
  std::string Key(const YAML::Node& key, const std::string& path) const;

  double Double(const YAML::Node& node, const std::string& path, double min, double max) const;
  long Int(const YAML::Node& node, const std::string& path, long min, long max) const;
  std::string String(const YAML::Node& node, const std::string& path) const;
  std::string Choice(const YAML::Node& node, const std::string& path, const std::vector<std::string>& allowed) const;
  std::vector<std::string> StringList(const YAML::Node& node, const std::string& path) const;
  std::vector<double> DoubleList(const YAML::Node& node, const std::string& path) const;
  // A plugin's options map as key/text pairs (sequences in flow form).
  std::vector<std::pair<std::string, std::string>> OptionMap(const YAML::Node& node, const std::string& path) const;

  const std::string& file() const { return file_; }
  // Runs `read`, turning any yaml-cpp exception that a check missed (a node
  // of an unexpected shape) into a ConfigError naming the file and line.
  template <class F>
  static auto Guarded(const std::string& file, F read) -> decltype(read()) {
    try {
      return read();
    } catch (const YAML::Exception& e) {
      ThrowGuardFailure(file, e);
    }
  }
  [[noreturn]] void Fail(const std::string& path, const std::string& what) const;
  // The same naming the node's line too ("file:12: path: what"), when it has one.
  [[noreturn]] void FailAt(const YAML::Node& node, const std::string& path, const std::string& what) const;

 private:
  [[noreturn]] static void ThrowGuardFailure(const std::string& file, const YAML::Exception& e);
  std::string file_;
  std::vector<std::string> overrides_;
};

}  // namespace incal

#endif  // INCAL_YAML_UTIL_H_
