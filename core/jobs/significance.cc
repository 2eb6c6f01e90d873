#include "jobs/significance.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdint>

#include "base/parallel_for.h"
#include "jobs/compare.h"

namespace incal {

namespace {

// The bootstrap's generator: SplitMix64 (Steele, Lea and Flood 2014), fast
// and the same on every platform; a draw below n by multiply-shift.
class SplitMix64 {
 public:
  explicit SplitMix64(uint64_t seed) : state_(seed) {}
  uint64_t Next() {
    uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  size_t Below(size_t n) { return static_cast<size_t>(((Next() >> 32) * static_cast<uint64_t>(n)) >> 32); }

 private:
  uint64_t state_;
};

// The resamples are made in this many chunks, each from its own stream
// (seed, chunk), whatever the number of jobs.
constexpr size_t kChunks = 16;

// The validation errors of one variant summed per resampling unit: squares
// and counts (RMS) and the largest (max) of each angle, so that a resample
// costs a pass over units, not stations.
struct UnitSums {
  double ss[3] = {0, 0, 0}, max[3] = {0, 0, 0};
  double n[3] = {0, 0, 0};
};

// Angle a (0 inc, 1 tf, 2 azi) of one station's errors, as the summary
// statistics count it: inclination always, toolface and azimuth where defined.
std::optional<double> Angle(const StationErrors& e, int a) {
  if (a == 0) return std::isfinite(e.d_inc) ? std::optional<double>(e.d_inc) : std::nullopt;
  if (e.excluded) return std::nullopt;
  const OptionalAngle& v = a == 1 ? e.d_tf : e.d_azi;
  return v ? std::optional<double>(*v) : std::nullopt;
}

// A column of comparison.csv as the bootstrap computes it: an angle's RMS or max.
struct Column {
  int angle;
  bool max;
};

// Each column's statistic over the units `drawn` (indices into `units`, with
// repeats) into out[column]; NaN where no drawn station has the angle. The
// bootstrap's hot loop: one pass over the draw for every column.
void Statistics(const UnitSums* units, const std::vector<size_t>& drawn, const std::vector<Column>& columns,
                bool need_max, double* out) {
  double ss[3] = {0, 0, 0}, cnt[3] = {0, 0, 0}, largest[3] = {0, 0, 0};
  for (size_t u : drawn) {
    const UnitSums& x = units[u];
    for (int a = 0; a < 3; ++a) ss[a] += x.ss[a], cnt[a] += x.n[a];
    if (need_max)
      for (int a = 0; a < 3; ++a)
        if (x.n[a] > 0) largest[a] = std::max(largest[a], x.max[a]);
  }
  for (size_t col = 0; col < columns.size(); ++col) {
    const int a = columns[col].angle;
    out[col] = cnt[a] == 0 ? NAN : columns[col].max ? largest[a] : std::sqrt(ss[a] / cnt[a]);
  }
}

// Which angle and statistic a validation column is.
void ColumnParts(RankColumn c, int* angle, bool* max) {
  switch (c) {
    case RankColumn::kValRmsInc: *angle = 0, *max = false; return;
    case RankColumn::kValRmsTf: *angle = 1, *max = false; return;
    case RankColumn::kValMaxInc: *angle = 0, *max = true; return;
    case RankColumn::kValMaxTf: *angle = 1, *max = true; return;
    case RankColumn::kValMaxAzi: *angle = 2, *max = true; return;
    default: *angle = 2, *max = false; return;
  }
}

double Quantile(std::vector<double>* v, double q) {
  const double at = q * static_cast<double>(v->size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(at));
  std::nth_element(v->begin(), v->begin() + static_cast<long>(lo), v->end());
  const double a = (*v)[lo];
  if (lo + 1 >= v->size()) return a;
  const double b = *std::min_element(v->begin() + static_cast<long>(lo) + 1, v->end());
  return a + (at - static_cast<double>(lo)) * (b - a);
}

std::string Figure(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%+.4f", v);
  return buf;
}

void AssessDataset(const SignificanceSpec& spec, int jobs, size_t d, Comparison* c, DatasetSignificance* out) {
  const CompareConfig& cfg = *c->config;
  const std::vector<size_t>& order = c->ranking[d];
  if (order.empty() || !c->outcomes[order.front()].ranked) {
    out->why_not = "no variant was ranked";
    return;
  }
  const bool magnetic = !c->datasets[d]->raw_b.empty();
  out->criterion = IsValidationColumn(cfg.rank_by) ? cfg.rank_by
                   : magnetic                      ? RankColumn::kValRmsAzi
                                                   : RankColumn::kValRmsInc;
  out->best = order.front();
  if (cfg.validation.kind == ValidationKind::kNone) {
    out->why_not = "nothing is held out (validation: none), so there are no validation errors to resample";
    return;
  }
  if (spec.resamples == 0) {
    out->why_not = "significance.resamples is 0";
    return;
  }
  // The resampling units: each station, or each fold when folds hold whole positions or runs out.
  const size_t n = c->datasets[d]->size();
  const bool by_fold = cfg.validation.LeavesPositionsOut();
  std::vector<long> unit_of(n, -1);
  const std::vector<Fold>& folds = c->folds[d];
  for (size_t f = 0; f < folds.size(); ++f)
    for (size_t s = 0; s < n; ++s)
      if (folds[f].validation[s]) unit_of[s] = by_fold ? static_cast<long>(f) : static_cast<long>(s);
  // The units present (held out, with the best variant's errors), numbered in order.
  std::vector<long> dense(by_fold ? folds.size() : n, -1);
  for (size_t s = 0; s < n; ++s)
    if (unit_of[s] >= 0 && c->outcomes[out->best].validation_errors[s]) dense[unit_of[s]] = 0;
  size_t n_units = 0;
  for (long& u : dense)
    if (u >= 0) u = static_cast<long>(n_units++);
  if (n_units < 2) {
    out->why_not = "fewer than two held-out " + std::string(by_fold ? "folds" : "stations") + " to resample";
    return;
  }
  out->unit = by_fold ? "fold" : "station";
  out->units = n_units;

  std::vector<size_t> ranked;
  for (size_t idx : order)
    if (c->outcomes[idx].ranked) ranked.push_back(idx);
  std::vector<std::vector<UnitSums>> sums(ranked.size(), std::vector<UnitSums>(n_units));
  for (size_t v = 0; v < ranked.size(); ++v) {
    const auto& errors = c->outcomes[ranked[v]].validation_errors;
    for (size_t s = 0; s < n; ++s) {
      if (unit_of[s] < 0 || !errors[s] || dense[unit_of[s]] < 0) continue;
      UnitSums& u = sums[v][static_cast<size_t>(dense[unit_of[s]])];
      for (int a = 0; a < 3; ++a)
        if (const std::optional<double> x = Angle(*errors[s], a)) {
          u.ss[a] += *x * *x;
          u.n[a] += 1;
          u.max[a] = std::max(u.max[a], std::abs(*x));
        }
    }
  }
  // The columns: val_rms_inc, _tf, _azi and the criterion.
  std::vector<Column> columns = {{0, false}, {1, false}, {2, false}, {0, false}};
  ColumnParts(out->criterion, &columns[3].angle, &columns[3].max);
  const bool need_max = columns[3].max;
  const size_t resamples = static_cast<size_t>(spec.resamples);
  // [variant][column][resample], NaN where a statistic is undefined: each
  // resample into its own slot, so that any number of jobs gives the same draws.
  std::vector<std::vector<std::vector<double>>> draws(
      ranked.size(), std::vector<std::vector<double>>(columns.size(), std::vector<double>(resamples, NAN)));
  const size_t chunks = std::min<size_t>(kChunks, resamples);
  ParallelFor(jobs, chunks, [&](size_t chunk, int) {
    SplitMix64 rng(spec.seed * 0x9e3779b97f4a7c15ULL + chunk);
    std::vector<size_t> drawn(n_units);
    std::vector<double> stat(ranked.size() * columns.size());
    for (size_t b = chunk * resamples / chunks; b < (chunk + 1) * resamples / chunks; ++b) {
      for (size_t k = 0; k < n_units; ++k) drawn[k] = rng.Below(n_units);
      for (size_t v = 0; v < ranked.size(); ++v)
        Statistics(sums[v].data(), drawn, columns, need_max, &stat[v * columns.size()]);
      for (size_t v = 1; v < ranked.size(); ++v)
        for (size_t col = 0; col < columns.size(); ++col)
          draws[v][col][b] = stat[v * columns.size() + col] - stat[col];
    }
  });
  for (auto& v : draws)
    for (auto& col : v) col.erase(std::remove_if(col.begin(), col.end(), [](double x) { return !std::isfinite(x); }), col.end());
  const double tail = 0.5 * (1 - spec.level);
  std::vector<size_t> every(n_units);  // the observed values: each unit once
  for (size_t k = 0; k < n_units; ++k) every[k] = k;
  std::vector<double> of_best(columns.size()), x(columns.size());
  Statistics(sums[0].data(), every, columns, true, of_best.data());
  for (size_t v = 0; v < ranked.size(); ++v) {
    VariantSignificance sig;
    Difference* diffs[] = {&sig.inc, &sig.tf, &sig.azi, &sig.criterion};
    Statistics(sums[v].data(), every, columns, true, x.data());
    for (size_t col = 0; col < columns.size(); ++col) {
      if (!std::isfinite(of_best[col]) || !std::isfinite(x[col])) continue;
      Difference& diff = *diffs[col];
      diff.value = x[col] - of_best[col];
      if (v == 0) {
        diff.lo = diff.hi = 0.0;
      } else if (draws[v][col].size() >= 2) {
        diff.lo = Quantile(&draws[v][col], tail);
        diff.hi = Quantile(&draws[v][col], 1 - tail);
      }
    }
    sig.same_as_best = sig.criterion.lo && sig.criterion.hi && *sig.criterion.lo - spec.negligible_deg <= 0 &&
                       *sig.criterion.hi + spec.negligible_deg >= 0;
    c->outcomes[ranked[v]].significance = sig;
  }
  // The one-standard-error rule: the fewest coefficients among those the same as the best.
  size_t pick = ranked.front(), same = 0;
  for (size_t idx : ranked) {
    const VariantOutcome& o = c->outcomes[idx];
    if (!o.significance || !o.significance->same_as_best) continue;
    ++same;
    const double k = o.summary.coefficients.value_or(1e300), k_pick = c->outcomes[pick].summary.coefficients.value_or(1e300);
    if (k < k_pick) pick = idx;
  }
  out->recommended = pick;
  c->outcomes[pick].significance->recommended = true;
  const VariantOutcome& p = c->outcomes[pick];
  const VariantOutcome& best = c->outcomes[out->best];
  const std::string criterion = ToString(out->criterion);
  char level[16];
  std::snprintf(level, sizeof level, "%g%%", 100 * spec.level);
  auto coefficients = [](const VariantOutcome& o) {
    return o.summary.coefficients ? std::to_string(static_cast<long>(*o.summary.coefficients)) : std::string("?");
  };
  if (pick == out->best) {
    out->reason = cfg.variants[p.variant].name + " is the best by " + criterion + ", and no variant with fewer "
                  "coefficients is the same as it within the " + std::string(level) + " interval (" +
                  std::to_string(same) + " of " + std::to_string(ranked.size()) + " ranked variants are the same as the best)";
  } else {
    const Difference& dd = p.significance->criterion;
    out->reason = cfg.variants[p.variant].name + ": " + coefficients(p) + " coefficients against the best's " +
                  coefficients(best) + " (" + cfg.variants[best.variant].name + "), and the same as the best by " +
                  criterion + " within the " + level + " interval (" + Figure(*dd.value) + " deg, [" +
                  Figure(*dd.lo) + ", " + Figure(*dd.hi) + "])";
  }
  out->assessed = true;
}

}  // namespace

void AssessSignificance(const SignificanceSpec& spec, int jobs, Comparison* c) {
  c->significance.assign(c->ranking.size(), DatasetSignificance());
  for (size_t d = 0; d < c->ranking.size(); ++d) AssessDataset(spec, jobs, d, c, &c->significance[d]);
}

}  // namespace incal
