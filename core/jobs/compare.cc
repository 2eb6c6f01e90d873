#include "jobs/compare.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>

#include "base/errors.h"
#include "base/parallel_for.h"

namespace incal {
namespace {

// Gaussian log-likelihood of the fit stations' residuals with one noise
// variance per triad, each at its maximum-likelihood value RSS/n: then
// -2 ln L = sum over triads of n (ln(2 pi RSS/n) + 1). The parameters are
// the free coefficients plus one variance per triad.
void InformationCriteria(const FitResult& r, ComparisonRow* row) {
  double m2logl = 0, n_total = 0;
  int groups = 0;
  for (int t = 0; t < 2; ++t) {
    const double rms = t == 0 ? r.evaluation.residual_rms_gravity : r.evaluation.residual_rms_magnetic;
    const bool present =
        t == 0 ? !r.data->raw_g.empty() && r.evaluation.residual_rms_gravity > 0 : r.evaluation.after.magnetic;
    if (!present || !(rms > 0)) continue;
    const double n = 3.0 * static_cast<double>(r.prepared.fit_stations);
    m2logl += n * (std::log(2 * M_PI * rms * rms) + 1);
    n_total += n;
    ++groups;
  }
  if (!groups) return;
  const double k = static_cast<double>(r.assessment.free_names.size()) + groups;
  row->aic = m2logl + 2 * k;
  row->bic = m2logl + k * std::log(n_total);
}

ComparisonRow RowFromFit(const FitResult& r, const CoverageLimits& limits) {
  ComparisonRow row;
  row.status = StatusOf(r.status);
  row.message = r.status_message;
  row.coefficients = static_cast<double>(r.assessment.free_names.size());
  row.iterations = r.solve.iterations;
  row.time_ms = r.time_total_ms;
  row.cost = r.solve.cost_final;
  InformationCriteria(r, &row);
  row.n_fit = r.prepared.fit_stations;
  row.n_val = r.prepared.holdout_stations;
  if (!r.data->raw_g.empty()) row.res_rms_g = r.evaluation.residual_rms_gravity;
  if (r.evaluation.after.magnetic) row.res_rms_b = r.evaluation.residual_rms_magnetic;
  row.fit = r.evaluation.after_fit;
  row.val = r.evaluation.after_holdout;
  row.has_val = r.prepared.holdout_stations > 0;
  size_t pass = 0, n = 0;
  for (size_t s = 0; s < r.data->size(); ++s)
    if (r.prepared.is_holdout[s] == row.has_val) ++n, pass += PassesFieldQc(r, s, limits);
  if (n) row.qc_pass_rate = static_cast<double>(pass) / static_cast<double>(n);
  for (const auto& c : r.coefficients)
    if (c.weak) row.weak.push_back(c.name);
  row.warnings = CoverageWarnings(r, limits);
  return row;
}

ComparisonRow ErrorRow(const std::string& message) {
  ComparisonRow row;
  row.status = RunStatus::kError;
  row.message = message;
  return row;
}

// One warning per kind over the folds: the worst, with the count of folds.
std::vector<CoverageWarning> Aggregate(const std::vector<ComparisonRow>& folds) {
  std::vector<CoverageWarning> out;
  for (const auto& f : folds)
    for (const auto& w : f.warnings) {
      auto it = std::find_if(out.begin(), out.end(), [&](const CoverageWarning& o) { return o.kind == w.kind; });
      if (it == out.end()) {
        out.push_back(w);
        out.back().text = "fold " + f.fold + ": " + w.text;
        continue;
      }
      ++it->folds;
      if (w.excess > it->excess) it->excess = w.excess, it->text = "fold " + f.fold + ": " + w.text;
    }
  for (auto& w : out)
    if (folds.size() > 1) w.text = "[" + std::to_string(w.folds) + " of " + std::to_string(folds.size()) + " folds] " + w.text;
  return out;
}

struct Task {
  size_t outcome, fit;  // fit == folds.size(): the fit of all stations
};

// What a comparison keeps of one fit, taken as soon as it ends, so that the
// fits' per-station results are never all held at once (5 000 variants x 6
// fits of 224 stations held 1.8 GB).
struct FitDigest {
  bool fitted = false;
  ComparisonRow row;
  std::vector<std::pair<size_t, StationErrors>> validation;  // held-out stations' errors
  size_t qc_pass = 0;  // of them, within the field QC limits
  std::shared_ptr<FitResult> kept;  // the representative fit, without its per-station results
};

FitDigest Digest(std::shared_ptr<FitResult> r, bool representative, const CoverageLimits& limits) {
  FitDigest d;
  d.fitted = true;
  d.row = RowFromFit(*r, limits);
  if (!r->evaluation.after.errors.empty())
    for (size_t s = 0; s < r->data->size(); ++s)
      if (r->prepared.is_holdout[s]) {
        d.validation.emplace_back(s, r->evaluation.after.errors[s]);
        d.qc_pass += PassesFieldQc(*r, s, limits);
      }
  if (representative) {
    // The reports take its coefficients and schedule only.
    r->evaluation.after = StationResults();
    std::vector<StationErrors>().swap(r->evaluation.before_errors);
    std::vector<float>().swap(r->evaluation.normalised_g);
    std::vector<float>().swap(r->evaluation.normalised_b);
    d.kept = std::move(r);
  }
  return d;
}

}  // namespace

std::optional<double> ComparisonRow::Column(RankColumn c) const {
  auto stat = [](const SummaryStats& s, bool max) -> std::optional<double> {
    if (!s.n) return std::nullopt;
    return max ? s.max_abs : s.rms;
  };
  if (IsValidationColumn(c) && !has_val) return std::nullopt;
  switch (c) {
    case RankColumn::kValRmsInc: return stat(val.inc, false);
    case RankColumn::kValRmsTf: return stat(val.tf, false);
    case RankColumn::kValRmsAzi: return stat(val.azi, false);
    case RankColumn::kValMaxInc: return stat(val.inc, true);
    case RankColumn::kValMaxTf: return stat(val.tf, true);
    case RankColumn::kValMaxAzi: return stat(val.azi, true);
    case RankColumn::kFitRmsInc: return stat(fit.inc, false);
    case RankColumn::kFitRmsTf: return stat(fit.tf, false);
    case RankColumn::kFitRmsAzi: return stat(fit.azi, false);
    case RankColumn::kAic: return aic;
    case RankColumn::kBic: return bic;
    case RankColumn::kCost: return cost;
    case RankColumn::kTimeMs: return time_ms;
  }
  return std::nullopt;
}

ExitCode Comparison::ExitCode() const {
  for (const auto& o : outcomes)
    if (!o.ranked) return kExitNotConverged;
  return kExitSuccess;
}

namespace {

bool FitsAllStations(const CompareConfig& config) {
  return config.validation.kind != ValidationKind::kHoldout && config.validation.kind != ValidationKind::kNone;
}

// Every dataset read and dealt into folds.
void LoadAndFold(const CompareConfig& config, Comparison* c) {
  for (const auto& path : config.datasets) {
    DatasetSpec spec = config.base.dataset;
    spec.path = path;
    if (config.validation.kind == ValidationKind::kLeaveGroupOut) spec.text_columns.push_back(config.validation.column);
    auto data = std::make_shared<Dataset>(ReadDataset(spec, DatasetRequirements{}));
    if (!data->has_angles) throw DataError(path + ": compare needs the stand angles (inc, tf, azi) to judge the variants");
    c->folds.push_back(MakeFolds(config.validation, *data, config.base.holdout, config.path));
    c->datasets.push_back(data);
  }
}

// An outcome per dataset x variant, and a task per fit of each: its folds,
// then (with folds) the fit of all stations.
std::vector<Task> PlanFits(const CompareConfig& config, Comparison* c) {
  std::vector<Task> tasks;
  for (size_t d = 0; d < config.datasets.size(); ++d)
    for (size_t v = 0; v < config.variants.size(); ++v) {
      VariantOutcome o;
      o.variant = v;
      o.dataset = d;
      c->outcomes.push_back(std::move(o));
      const size_t fits = c->folds[d].size() + (FitsAllStations(config) ? 1 : 0);
      for (size_t f = 0; f < fits; ++f) tasks.push_back({c->outcomes.size() - 1, f});
    }
  return tasks;
}

// One task's fit, digested; a variant without a config, or a fit that
// throws, is its error text.
FitDigest FitTask(const CompareConfig& config, const Comparison& c, const PluginRegistry& plugins, const Task& t,
                  std::string* error) {
  const VariantOutcome& o = c.outcomes[t.outcome];
  const CompareVariant& variant = config.variants[o.variant];
  const std::vector<Fold>& folds = c.folds[o.dataset];
  if (!variant.config) {
    *error = variant.error;
    return FitDigest();
  }
  try {
    FitConfig fc = *variant.config;
    fc.dataset.path = config.datasets[o.dataset];
    fc.holdout = HoldoutSpec();
    if (t.fit < folds.size() && config.validation.kind != ValidationKind::kNone) {
      fc.holdout.kind = HoldoutSpec::kMask;
      fc.holdout.mask = folds[t.fit].validation;
    }
    auto r = std::make_shared<FitResult>(Fit(fc, plugins, std::const_pointer_cast<Dataset>(c.datasets[o.dataset])));
    const bool representative = FitsAllStations(config) ? t.fit == folds.size() : true;
    return Digest(std::move(r), representative, config.coverage);
  } catch (const std::exception& e) {
    *error = e.what();
    return FitDigest();
  }
}

// Outcome o's rows from its digests (results and errors from *next on, in
// task order), its summary pooled over the folds, and whether it is ranked.
void PoolOutcome(const CompareConfig& config, const Comparison& c, std::vector<FitDigest>* results,
                 const std::vector<std::string>& errors, size_t* next, VariantOutcome* o) {
  const bool all_fit = FitsAllStations(config);
  const std::vector<Fold>& folds = c.folds[o->dataset];
  const Dataset& data = *c.datasets[o->dataset];
  const std::string variant = config.variants[o->variant].name;
  size_t& i = *next;
  o->validation_errors.assign(data.size(), std::nullopt);
  std::vector<StationErrors> pooled(data.size());
  std::vector<bool> present(data.size(), false);
  size_t qc_pass = 0, qc_n = 0;
  std::string fold_problems;
  for (size_t f = 0; f < folds.size(); ++f, ++i) {
    FitDigest& digest = (*results)[i];
    ComparisonRow row = digest.fitted ? std::move(digest.row) : ErrorRow(errors[i]);
    row.variant = variant;
    row.dataset = data.path;
    row.fold = folds[f].name;
    if (row.status != RunStatus::kConverged)
      fold_problems += (fold_problems.empty() ? "" : "; ") + ("fold " + row.fold + ": " + ToString(row.status) + " (" + row.message + ")");
    for (const auto& [s, e] : digest.validation) {
      pooled[s] = e;
      present[s] = true;
      o->validation_errors[s] = e;
      ++qc_n;
    }
    qc_pass += digest.qc_pass;
    if (!all_fit && digest.kept) o->representative = digest.kept;
    o->folds.push_back(std::move(row));
  }
  if (all_fit) {
    FitDigest& digest = (*results)[i];
    ComparisonRow s = digest.fitted ? std::move(digest.row) : ErrorRow(errors[i]);
    if (digest.kept) o->representative = digest.kept;
    ++i;
    s.warnings = Aggregate(o->folds);
    const bool magnetic = !data.raw_b.empty();
    s.val = SummariseErrors(pooled, magnetic, present, true);
    s.has_val = qc_n > 0;
    s.n_val = qc_n;
    s.qc_pass_rate = qc_n ? std::optional<double>(static_cast<double>(qc_pass) / qc_n) : std::nullopt;
    o->summary = std::move(s);
  } else {
    o->summary = o->folds.front();
    if (config.validation.kind == ValidationKind::kNone) o->validation_errors.assign(data.size(), std::nullopt);
  }
  o->summary.variant = variant;
  o->summary.dataset = data.path;
  o->summary.fold = "all";
  o->summary.summary = true;
  if (o->representative) {
    auto sched = ScheduleWarnings(*o->representative, config.coverage);
    o->summary.warnings.insert(o->summary.warnings.end(), sched.begin(), sched.end());
  }
  o->ranked = o->summary.status == RunStatus::kConverged && fold_problems.empty();
  if (o->summary.status != RunStatus::kConverged)
    o->not_ranked_reason = ToString(o->summary.status) + (": " + o->summary.message);
  else if (!fold_problems.empty())
    o->not_ranked_reason = fold_problems;
}

// Per dataset, ranked outcomes first, by config.rank_by (smaller first),
// those without the column last; ties keep the variants' order.
void Rank(const CompareConfig& config, Comparison* c) {
  c->ranking.resize(config.datasets.size());
  for (size_t k = 0; k < c->outcomes.size(); ++k) c->ranking[c->outcomes[k].dataset].push_back(k);
  for (auto& order : c->ranking)
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
      const VariantOutcome& x = c->outcomes[a];
      const VariantOutcome& y = c->outcomes[b];
      if (x.ranked != y.ranked) return x.ranked;
      const auto vx = x.summary.Column(config.rank_by), vy = y.summary.Column(config.rank_by);
      if (vx.has_value() != vy.has_value()) return vx.has_value();
      return vx && *vx < *vy;
    });
}

}  // namespace

Comparison RunComparison(const CompareConfig& config, const PluginRegistry& plugins, const CompareOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  Comparison c;
  c.config = &config;
  LoadAndFold(config, &c);
  const std::vector<Task> tasks = PlanFits(config, &c);

  // Each fit's digest into its own slot, so the order of completion does not matter.
  std::vector<FitDigest> results(tasks.size());
  std::vector<std::string> errors(tasks.size());
  std::mutex progress_mutex;
  CompareProgress progress;
  progress.total = tasks.size();
  ParallelFor(options.jobs, tasks.size(), [&](size_t i, int) {
    results[i] = FitTask(config, c, plugins, tasks[i], &errors[i]);
    const VariantOutcome& o = c.outcomes[tasks[i].outcome];
    const std::vector<Fold>& folds = c.folds[o.dataset];
    const std::string fold_name = tasks[i].fit < folds.size() ? folds[tasks[i].fit].name : "all";
    std::lock_guard<std::mutex> lock(progress_mutex);
    ++progress.done;
    const RunStatus status = results[i].fitted ? results[i].row.status : RunStatus::kError;
    if (status != RunStatus::kConverged) ++progress.failed;
    progress.last = config.variants[o.variant].name + " / " + c.datasets[o.dataset]->path + " / fold " + fold_name +
                    ": " + ToString(status);
    if (options.progress) options.progress(progress);
  });

  size_t next = 0;  // rows and summaries, in task order
  for (auto& o : c.outcomes) PoolOutcome(config, c, &results, errors, &next, &o);
  Rank(config, &c);
  const auto t1 = std::chrono::steady_clock::now();
  AssessSignificance(config.significance, options.jobs, &c);
  c.significance_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count();
  c.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return c;
}

}  // namespace incal
