// One name table per enumeration: the string form configs, reports and
// messages use, both ways. An enumeration's .cc holds its table,
//   constexpr EnumName<Strategy> kStrategyNames[] = {{Strategy::kJoint, "joint"}, ...};
// and defines its ToString, FromString and AllStrings<E> from it.
#ifndef INCAL_BASE_ENUM_NAMES_H_
#define INCAL_BASE_ENUM_NAMES_H_

#include <cstddef>
#include <string>
#include <vector>

namespace incal {

template <class E>
struct EnumName {
  E value;
  const char* name;
};

// The name of v; the table's first name for a value it lacks (none should).
template <class E, size_t N>
const char* NameOf(const EnumName<E> (&table)[N], E v) {
  for (const auto& e : table)
    if (e.value == v) return e.name;
  return table[0].name;
}

// The value named s; false (and *v unchanged) for any other text.
template <class E, size_t N>
bool ValueOf(const EnumName<E> (&table)[N], const std::string& s, E* v) {
  for (const auto& e : table)
    if (s == e.name) {
      *v = e.value;
      return true;
    }
  return false;
}

template <class E, size_t N>
std::vector<std::string> NamesOf(const EnumName<E> (&table)[N]) {
  std::vector<std::string> out;
  for (const auto& e : table) out.emplace_back(e.name);
  return out;
}

// Every name of an enumeration, in its table's order (for messages and
// suggestions); defined beside each enumeration's table.
template <class E>
std::vector<std::string> AllStrings();

}  // namespace incal

#endif  // INCAL_BASE_ENUM_NAMES_H_
