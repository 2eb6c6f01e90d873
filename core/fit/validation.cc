#include "fit/validation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>
#include <random>

#include "base/errors.h"
#include "fit/fit.h"

namespace incal {

const char* ToString(ValidationKind k) {
  switch (k) {
    case ValidationKind::kHoldout: return "holdout";
    case ValidationKind::kKFold: return "kfold";
    case ValidationKind::kLeaveOneInclinationOut: return "leave-one-inclination-out";
    case ValidationKind::kLeaveToolfaceSectorOut: return "leave-toolface-sector-out";
    case ValidationKind::kLeaveGroupOut: return "leave-group-out";
    case ValidationKind::kNone: return "none";
  }
  return "?";
}

size_t Fold::count() const { return static_cast<size_t>(std::count(validation.begin(), validation.end(), true)); }

namespace {

std::string Degrees(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// Folds from a label per station, in order of first appearance of the key.
template <class Key>
std::vector<Fold> FoldsByKey(const std::vector<Key>& key, const std::vector<std::string>& names_by_key) {
  std::map<Key, size_t> index;
  std::vector<Fold> folds;
  for (size_t s = 0; s < key.size(); ++s) {
    auto it = index.find(key[s]);
    if (it == index.end()) {
      it = index.emplace(key[s], folds.size()).first;
      folds.push_back({names_by_key[s], std::vector<bool>(key.size(), false)});
    }
    folds[it->second].validation[s] = true;
  }
  return folds;
}

void RequireAngles(const Dataset& d, const std::string& where, const char* kind) {
  if (!d.has_angles)
    throw DataError(d.path + ": validation kind " + kind + " needs the stand angles (inc, tf, azi) (" + where + ")");
}

std::vector<Fold> KFolds(const ValidationSpec& spec, const Dataset& d, const std::string& where) {
  const size_t n = d.size();
  if (spec.k < 2 || static_cast<size_t>(spec.k) > n)
    throw ConfigError(where + ": validation.k: " + std::to_string(spec.k) + " folds for " + std::to_string(n) +
                      " stations in " + d.path + "; expected 2 to the station count");
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::mt19937_64 rng(spec.seed);
  std::shuffle(order.begin(), order.end(), rng);
  std::vector<Fold> folds;
  for (long f = 0; f < spec.k; ++f) folds.push_back({std::to_string(f + 1), std::vector<bool>(n, false)});
  for (size_t i = 0; i < n; ++i) folds[i % spec.k].validation[order[i]] = true;
  return folds;
}

// Clusters of stand inclinations no more than tolerance_deg apart.
std::vector<Fold> InclinationFolds(const ValidationSpec& spec, const Dataset& d, const std::string& where) {
  RequireAngles(d, where, "leave-one-inclination-out");
  const size_t n = d.size();
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return d.angles[a].inc_deg < d.angles[b].inc_deg; });
  std::vector<long> cluster(n);
  std::vector<std::string> names(n);
  long c = -1;
  double last = -1e300, first = 0;
  for (size_t i = 0; i < n; ++i) {
    const double inc = d.angles[order[i]].inc_deg;
    if (inc - last > spec.tolerance_deg) ++c, first = inc;
    last = inc;
    cluster[order[i]] = c;
    names[order[i]] = "inc " + Degrees(first);
  }
  return FoldsByKey(cluster, names);
}

std::vector<Fold> ToolfaceSectorFolds(const ValidationSpec& spec, const Dataset& d, const std::string& where) {
  RequireAngles(d, where, "leave-toolface-sector-out");
  const size_t n = d.size();
  std::vector<long> sector(n);
  std::vector<std::string> names(n);
  for (size_t s = 0; s < n; ++s) {
    const double tf = WrapDegrees360(d.angles[s].tf_deg);
    sector[s] = static_cast<long>(std::floor(tf / spec.sector_deg));
    const double lo = sector[s] * spec.sector_deg;
    names[s] = "tf " + Degrees(lo) + "-" + Degrees(std::min(360.0, lo + spec.sector_deg));
  }
  std::vector<Fold> folds = FoldsByKey(sector, names);
  std::sort(folds.begin(), folds.end(),
            [](const Fold& a, const Fold& b) { return std::stod(a.name.substr(3)) < std::stod(b.name.substr(3)); });
  return folds;
}

std::vector<Fold> GroupFolds(const ValidationSpec& spec, const Dataset& d, const std::string& where) {
  auto it = d.text.find(spec.column);
  if (it == d.text.end())
    throw DataError(d.path + ": validation kind leave-group-out needs the column '" + spec.column + "' (" + where +
                    ")");
  std::vector<std::string> names = it->second;
  for (auto& s : names) s = spec.column + " " + s;
  return FoldsByKey(it->second, names);
}

}  // namespace

std::vector<Fold> MakeFolds(const ValidationSpec& spec, const Dataset& d, const HoldoutSpec& base_holdout,
                            const std::string& where) {
  std::vector<Fold> folds;
  switch (spec.kind) {
    case ValidationKind::kNone: return {{"all", std::vector<bool>(d.size(), false)}};
    case ValidationKind::kHoldout:
      if (base_holdout.kind == HoldoutSpec::kNone)
        throw ConfigError(where + ": validation kind holdout uses the base config's evaluation.holdout, which is none");
      folds.push_back({"holdout", SelectHoldout(base_holdout, d)});
      break;
    case ValidationKind::kKFold: folds = KFolds(spec, d, where); break;
    case ValidationKind::kLeaveOneInclinationOut: folds = InclinationFolds(spec, d, where); break;
    case ValidationKind::kLeaveToolfaceSectorOut: folds = ToolfaceSectorFolds(spec, d, where); break;
    case ValidationKind::kLeaveGroupOut: folds = GroupFolds(spec, d, where); break;
  }
  if (folds.size() < 2 && spec.kind != ValidationKind::kHoldout)
    throw DataError(d.path + ": validation kind " + ToString(spec.kind) + " finds " + std::to_string(folds.size()) +
                    " group(s) of stations; it needs at least 2 (" + where + ")");
  if (folds.size() > 1000)
    throw ConfigError(where + ": validation kind " + ToString(spec.kind) + " makes " + std::to_string(folds.size()) +
                      " folds of " + d.path + " (at most 1000); use kfold, or a larger tolerance or sector");
  return folds;
}

ValidationSpec ReadValidationSpec(const YamlReader& r, YAML::Node n, const std::string& key) {
  ValidationSpec v;
  if (!n.IsDefined() || n.IsNull()) return v;
  const std::vector<std::string> kinds = {"holdout", "kfold", "leave-one-inclination-out",
                                          "leave-toolface-sector-out", "leave-group-out", "none"};
  if (n.IsScalar()) {
    YAML::Node m(YAML::NodeType::Map);
    m["kind"] = n.Scalar();
    n.reset(m);
  }
  // `{leave-group-out: {column: run}}` is the same as `{kind: leave-group-out, column: run}`.
  if (n.IsMap() && n.size() == 1 && !n["kind"]) {
    const std::string k = r.Key(n.begin()->first, key);
    if (std::find(kinds.begin(), kinds.end(), k) != kinds.end()) {
      YAML::Node m = n.begin()->second.IsMap() ? YAML::Clone(n.begin()->second) : YAML::Node(YAML::NodeType::Map);
      m["kind"] = k;
      n.reset(m);
    }
  }
  r.CheckKeys(n, key, {"kind", "k", "seed", "sector_deg", "tolerance_deg", "column"});
  if (!n["kind"]) r.Fail(key + ".kind", "missing; expected one of holdout, kfold, leave-one-inclination-out, "
                                            "leave-toolface-sector-out, leave-group-out, none");
  const std::string kind = r.Choice(n["kind"], key + ".kind", kinds);
  v.kind = static_cast<ValidationKind>(std::find(kinds.begin(), kinds.end(), kind) - kinds.begin());
  auto only = [&](const char* name, ValidationKind k) {
    if (n[name] && v.kind != k) r.Fail(key + "." + name, std::string("only meaningful with kind ") + ToString(k));
  };
  only("k", ValidationKind::kKFold);
  only("sector_deg", ValidationKind::kLeaveToolfaceSectorOut);
  only("tolerance_deg", ValidationKind::kLeaveOneInclinationOut);
  only("column", ValidationKind::kLeaveGroupOut);
  if (n["seed"] && v.kind != ValidationKind::kKFold) r.Fail(key + ".seed", "only meaningful with kind kfold");
  if (n["k"]) v.k = r.Int(n["k"], key + ".k", 2, 1000);
  if (n["seed"]) v.seed = static_cast<unsigned long>(r.Int(n["seed"], key + ".seed", 0, 4294967295L));
  if (n["sector_deg"]) v.sector_deg = r.Double(n["sector_deg"], key + ".sector_deg", 1, 180);
  if (n["tolerance_deg"]) v.tolerance_deg = r.Double(n["tolerance_deg"], key + ".tolerance_deg", 0, 90);
  if (v.kind == ValidationKind::kLeaveGroupOut) {
    if (!n["column"]) r.Fail(key + ".column", "missing; expected the column naming each station's group, e.g. run");
    v.column = r.String(n["column"], key + ".column");
  }
  return v;
}

}  // namespace incal
