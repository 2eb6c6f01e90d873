#include "geometry/axes.h"

#include "base/errors.h"

namespace incal {

AxisMap AxisMap::FromPreset(const std::string& name, const std::string& key) {
  if (name == "iscwsa") return AxisMap();
  if (name == "x-reference") return FromEntries({"-y", "x", "z"}, key);
  throw ConfigError(key + ": unknown axis preset '" + name +
                    "'; expected iscwsa, x-reference, or a list such as [-y, x, z]");
}

AxisMap AxisMap::FromEntries(const std::vector<std::string>& entries, const std::string& key) {
  if (entries.size() != 3)
    throw ConfigError(key + ": expected three entries such as [-y, x, z]; got " +
                      std::to_string(entries.size()));
  AxisMap m;
  bool used[3] = {false, false, false};
  for (int i = 0; i < 3; ++i) {
    std::string e = entries[i];
    double sign = 1;
    if (!e.empty() && (e[0] == '-' || e[0] == '+')) {
      sign = e[0] == '-' ? -1 : 1;
      e = e.substr(1);
    }
    if (e != "x" && e != "y" && e != "z")
      throw ConfigError(key + "[" + std::to_string(i) + "]: expected x, y or z with an optional sign; got '" +
                        entries[i] + "'");
    const int src = e[0] - 'x';
    if (used[src]) throw ConfigError(key + ": raw axis '" + e + "' is used twice; expected a permutation");
    used[src] = true;
    m.source_[i] = src;
    m.sign_[i] = sign;
  }
  // Determinant of a signed permutation: product of signs times the parity.
  int inversions = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = i + 1; j < 3; ++j)
      if (m.source_[i] > m.source_[j]) ++inversions;
  const double det = m.sign_[0] * m.sign_[1] * m.sign_[2] * (inversions % 2 ? -1 : 1);
  if (det < 0)
    throw ConfigError(key +
                      ": this mapping is a reflection (determinant -1); flip two axes, not one, "
                      "to keep the triad right-handed");
  return m;
}

std::vector<std::string> AxisMap::Entries() const {
  std::vector<std::string> out;
  for (int i = 0; i < 3; ++i)
    out.push_back(std::string(sign_[i] < 0 ? "-" : "") + static_cast<char>('x' + source_[i]));
  return out;
}

bool AxisMap::IsIdentity() const {
  for (int i = 0; i < 3; ++i)
    if (source_[i] != i || sign_[i] != 1) return false;
  return true;
}

}  // namespace incal
