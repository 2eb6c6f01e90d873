// Axis mappings: a signed permutation applied to each raw triad on input
// (docs/conventions.md, "Axis mappings"). `[-y, x, z]`: tool X = -raw y, ...
#ifndef INCAL_AXES_H_
#define INCAL_AXES_H_

#include <array>
#include <string>
#include <vector>

namespace incal {

class AxisMap {
 public:
  AxisMap() = default;  // iscwsa: identity
  // From a preset name ("iscwsa", "x-reference") or three entries such as
  // {"-y", "x", "z"}. Throws ConfigError naming `key` when it is not a proper
  // rotation (determinant +1) or an entry is malformed.
  static AxisMap FromPreset(const std::string& name, const std::string& key);
  static AxisMap FromEntries(const std::vector<std::string>& entries, const std::string& key);

  // tool[i] = sign[i] * raw[source[i]]
  void Apply(const double* raw, double* tool) const {
    for (int i = 0; i < 3; ++i) tool[i] = sign_[i] * raw[source_[i]];
  }
  // Text form, e.g. "[-y, x, z]", for coefficients.yaml.
  std::vector<std::string> Entries() const;
  bool IsIdentity() const;

 private:
  std::array<int, 3> source_{{0, 1, 2}};
  std::array<double, 3> sign_{{1, 1, 1}};
};

}  // namespace incal

#endif  // INCAL_AXES_H_
