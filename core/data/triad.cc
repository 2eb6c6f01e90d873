#include "data/triad.h"

namespace incal {
namespace {

constexpr EnumName<Triad> kTriadNames[] = {{Triad::kGravity, "gravity"}, {Triad::kMagnetic, "magnetic"}};

}  // namespace

const char* ToString(Triad v) { return NameOf(kTriadNames, v); }
bool FromString(const std::string& s, Triad* v) { return ValueOf(kTriadNames, s, v); }
template <>
std::vector<std::string> AllStrings<Triad>() { return NamesOf(kTriadNames); }

}  // namespace incal
