#include "incal/fit_types.h"

namespace incal {
namespace {

template <class E, size_t N>
bool Lookup(const std::string& s, const E (&values)[N], E* v) {
  for (E e : values)
    if (s == ToString(e)) {
      *v = e;
      return true;
    }
  return false;
}

constexpr FitStatus kStatuses[] = {FitStatus::kConverged, FitStatus::kNotConverged, FitStatus::kFailed};
constexpr Strategy kStrategies[] = {Strategy::kJoint, Strategy::kStepwise};
constexpr LossKind kLosses[] = {LossKind::kNone, LossKind::kHuber, LossKind::kCauchy};
constexpr ObjectiveKind kObjectives[] = {ObjectiveKind::kReference, ObjectiveKind::kInvariant};

template <class E, size_t N>
std::vector<std::string> Strings(const E (&values)[N]) {
  std::vector<std::string> out;
  for (E e : values) out.emplace_back(ToString(e));
  return out;
}

}  // namespace

const char* ToString(FitStatus v) {
  switch (v) {
    case FitStatus::kConverged: return "converged";
    case FitStatus::kNotConverged: return "not_converged";
    case FitStatus::kFailed: return "failed";
  }
  return "failed";
}
const char* ToString(Strategy v) { return v == Strategy::kStepwise ? "stepwise" : "joint"; }
const char* ToString(LossKind v) {
  switch (v) {
    case LossKind::kNone: return "none";
    case LossKind::kHuber: return "huber";
    case LossKind::kCauchy: return "cauchy";
  }
  return "none";
}
const char* ToString(ObjectiveKind v) { return v == ObjectiveKind::kInvariant ? "invariant" : "reference"; }

bool FromString(const std::string& s, FitStatus* v) { return Lookup(s, kStatuses, v); }
bool FromString(const std::string& s, Strategy* v) { return Lookup(s, kStrategies, v); }
bool FromString(const std::string& s, LossKind* v) { return Lookup(s, kLosses, v); }
bool FromString(const std::string& s, ObjectiveKind* v) { return Lookup(s, kObjectives, v); }

template <>
std::vector<std::string> AllStrings<FitStatus>() { return Strings(kStatuses); }
template <>
std::vector<std::string> AllStrings<Strategy>() { return Strings(kStrategies); }
template <>
std::vector<std::string> AllStrings<LossKind>() { return Strings(kLosses); }
template <>
std::vector<std::string> AllStrings<ObjectiveKind>() { return Strings(kObjectives); }

}  // namespace incal
