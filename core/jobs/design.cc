#include "jobs/design.h"

#include <algorithm>
#include <chrono>
#include <functional>
#include <cmath>
#include <limits>
#include <numeric>

#include "base/errors.h"
#include "base/number_text.h"
#include "base/text_join.h"
#include "data/dataset.h"
#include "jobs/optimal_design.h"
#include "jobs/stand_route.h"
#include "problem/covariance.h"

namespace incal {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::vector<double> TargetSigmas(const DesignConfig& c, const StandInformation& info) {
  if (c.target.kind == DesignTargetKind::kWeakLimits) return info.weak_limits();
  std::vector<double> t(info.num_free(), kInf);
  for (const auto& [name, sigma] : c.target.sigmas) {
    const auto it = std::find(info.names().begin(), info.names().end(), name);
    if (it == info.names().end())
      throw ConfigError(c.config_path + ": target.sigmas." + name + ": not a free coefficient of model '" +
                        c.fit.model.plugin + "' (fixed, unused or unknown); the free ones are " +
                        Join(info.names(), ", "));
    t[static_cast<size_t>(it - info.names().begin())] = sigma;
  }
  return t;
}

TargetGap Gap(const SchedulePrediction& p, const std::vector<double>& target, const DesignConfig& c) {
  TargetGap g;
  if (!p.determined) return {kInf, std::nullopt};
  if (c.target.kind == DesignTargetKind::kAzimuthRms) {
    g.ratio = p.angles.azim_validation_deg / c.target.azimuth_rms_deg;
    return g;
  }
  for (size_t j = 0; j < target.size(); ++j)
    if (std::isfinite(target[j]) && (!g.coefficient || p.sigma[j] / target[j] > g.ratio))
      g.ratio = p.sigma[j] / target[j], g.coefficient = j;
  return g;
}

// Every sigma at most its bound (the --compare schedule's sigmas).
bool AllWithin(const SchedulePrediction& p, const Eigen::VectorXd& bound) {
  return p.determined && (p.sigma.array() <= bound.array() * (1 + 1e-12)).all();
}

std::string SigmaText(const Design& d, size_t j, double sigma) {
  return d.names[j] + " at sigma " + FormatG(sigma, 3) + " " + d.units[j] + " (target " +
         FormatG(d.target_sigma[j], 3) + ")";
}

// all_candidates: `best` is what every candidate together gives (so more
// positions would not help), otherwise the best of stand.max_positions.
[[noreturn]] void Unreachable(const DesignConfig& c, const Design& d, const SchedulePrediction& best,
                              const TargetGap& gap, const std::string& with, bool all_candidates) {
  std::string what;
  if (gap.coefficient)
    what = SigmaText(d, *gap.coefficient, best.sigma[*gap.coefficient]);
  else
    what = "the predicted validation AZIM RMS at " + FormatG(best.angles.azim_validation_deg, 3) + " deg (target " +
           FormatG(c.target.azimuth_rms_deg, 3) + "; the sensor noise of one reading alone gives " +
           FormatG(std::sqrt(std::max(0.0, std::pow(best.angles.azim_validation_deg, 2) -
                                               std::pow(best.angles.azim_deg, 2))),
                   3) +
           " deg)";
  throw ConfigError(c.config_path + ": target: no schedule meets it: " + with + " leave " + what +
                    "; relax the target, lower the noise, take more readings per position (stand.repeat)" +
                    (all_candidates ? ", or add candidate positions that inform it"
                                    : ", or allow more positions (stand.max_positions)"));
}

// The greedy sequence with its curve: on to 4 times (at least 30 more) the
// positions where it meets the target, or max_positions.
struct GreedyRun {
  std::vector<size_t> chosen;
  std::vector<DesignStep> curve;
  size_t met_at = 0;  // 0: not met
};

GreedyRun RunGreedy(const DesignSearch& start, const StandInformation& cand, const DesignConfig& c, const Design& d,
                    const std::function<bool(const SchedulePrediction&)>& met, bool keep_curve,
                    const std::function<void(const std::string&)>& progress) {
  DesignSearch search = start;
  GreedyRun g;
  size_t end = d.max_positions;
  const size_t p = cand.num_free();
  while (search.chosen().size() < end && search.AddBest()) {
    const size_t n = search.chosen().size();
    if (n * cand.rows_per_position() * static_cast<size_t>(c.repeat) < p) continue;
    // The angles only where they are shown or judged.
    const SchedulePrediction pred = cand.Predict(cand.Information(search.chosen(), static_cast<double>(c.repeat)),
                                                 keep_curve || c.target.kind == DesignTargetKind::kAzimuthRms);
    if (!pred.determined) continue;
    if (keep_curve) g.curve.push_back({n, pred, Gap(pred, d.target_sigma, c)});
    if (progress) progress(std::to_string(n) + " positions" + (keep_curve ? ": worst sigma/target " + FormatG(g.curve.back().gap.ratio, 3) : std::string()));
    if (!g.met_at && n >= d.min_positions && met(pred)) {
      g.met_at = n;
      if (!keep_curve) break;
      end = std::min(d.max_positions, std::max(4 * n, n + 30));
    }
  }
  g.chosen = search.chosen();
  return g;
}

std::vector<size_t> Indices(size_t n) {
  std::vector<size_t> v(n);
  std::iota(v.begin(), v.end(), size_t{0});
  return v;
}

std::vector<size_t> Prefix(const std::vector<size_t>& v, size_t n) { return {v.begin(), v.begin() + static_cast<long>(n)}; }

// Exchange refinement of a greedy run that met the target: its prefix
// improved, then fewer positions while an exchanged design still meets it.
// Beyond kMaxRefined positions the greedy prefix is kept (an exchange pass
// ranks every candidate for every position).
constexpr size_t kMaxRefined = 60;
std::vector<size_t> Refine(const DesignSearch& search, const StandInformation& cand, const DesignConfig& c,
                           const Design& d, const GreedyRun& g, const std::function<bool(const SchedulePrediction&)>& met) {
  std::vector<size_t> chosen = Prefix(g.chosen, g.met_at);
  if (g.met_at > kMaxRefined) return chosen;
  const double w = static_cast<double>(c.repeat);
  const std::vector<size_t> exchanged = search.Exchange(chosen);
  if (met(cand.Predict(cand.Information(exchanged, w)))) chosen = exchanged;
  const double readings = static_cast<double>(cand.rows_per_position()) * w;
  // Each smaller count starts from the greedy prefix and from the last
  // design that met the target less its least useful position.
  for (size_t n = g.met_at - 1; n >= d.min_positions && n * readings >= cand.num_free(); --n) {
    bool found = false;
    for (const std::vector<size_t>& start : {Prefix(g.chosen, n), search.Drop(chosen)}) {
      const std::vector<size_t> fewer = search.Exchange(start);
      if (met(cand.Predict(cand.Information(fewer, w)))) {
        chosen = fewer, found = true;
        break;
      }
    }
    if (!found) break;
  }
  return chosen;
}

ComparedSchedule CompareSchedule(const DesignConfig& c, const PluginRegistry& plugins, const StandInformation& cand,
                                 const Design& d, const DesignSearch& design_search, const std::string& path,
                                 int jobs, const std::function<void(const std::string&)>& progress) {
  ComparedSchedule out;
  out.path = path;
  DatasetSpec spec;
  spec.path = path;
  DatasetRequirements need;
  need.angles = true;
  const Dataset rows = ReadDataset(spec, need);
  if (rows.size() == 0) throw DataError(path + ": no rows; --compare needs a schedule (inc, tf, azi columns)");
  out.positions = rows.size();
  const StandInformation info(c, plugins, rows.angles, rows.has_temp ? rows.temp : std::vector<double>{}, path);
  if (info.names() != cand.names())
    throw DataError(path + ": the schedule leaves other coefficients free than the candidates do (" +
                    Join(info.names(), ", ") + "); give it the same columns (temp) as the stand");
  const std::vector<size_t> all = Indices(info.size());
  out.prediction = cand.Predict(info.Information(all, 1.0));
  out.gap = Gap(out.prediction, d.target_sigma, c);
  out.change_cost = PathCost(rows.angles, all, c.cost);
  if (!out.prediction.determined) return out;
  const double worst = out.gap.ratio;
  auto within_worst = [&](const SchedulePrediction& p) { return Gap(p, d.target_sigma, c).ratio <= worst; };
  if (progress) progress("compare: designed positions for " + path + "'s worst sigma/target");
  const GreedyRun for_worst = RunGreedy(design_search, cand, c, d, within_worst, false, progress);
  if (for_worst.met_at)
    out.designed_for_worst = Refine(design_search, cand, c, d, for_worst, within_worst).size();
  const Eigen::VectorXd bound = out.prediction.sigma;
  const DesignSearch search(cand, static_cast<double>(c.repeat), {bound.data(), bound.data() + bound.size()},
                            DesignCriterion::kWorstSigma, jobs);
  auto within_every = [&](const SchedulePrediction& p) { return AllWithin(p, bound); };
  if (progress) progress("compare: designed positions for every one of " + path + "'s sigmas");
  const GreedyRun g = RunGreedy(search, cand, c, d, within_every, false, progress);
  if (g.met_at) out.designed_for_every = Refine(search, cand, c, d, g, within_every).size();
  return out;
}

}  // namespace

Design RunDesign(const DesignConfig& c, const PluginRegistry& plugins, const DesignOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  if (c.candidates.empty()) throw ConfigError(c.config_path + ": stand: no candidate positions");
  const StandInformation cand(c, plugins, c.candidates, c.candidate_temp_c, c.config_path + ": stand's candidates");
  Design d;
  d.names = cand.names();
  d.units = cand.units();
  d.candidates = cand.size();
  d.target_sigma = TargetSigmas(c, cand);
  const size_t p = cand.num_free();
  const double readings = static_cast<double>(cand.rows_per_position() * static_cast<size_t>(c.repeat));
  d.min_positions = static_cast<size_t>(std::ceil(c.target.min_redundancy * p / readings - 1e-12));
  d.max_positions = std::min(cand.size(), c.max_positions > 0 ? static_cast<size_t>(c.max_positions) : cand.size());
  if (d.min_positions > d.max_positions)
    throw ConfigError(c.config_path + ": stand: " + std::to_string(d.max_positions) + " positions at most, but " +
                      std::to_string(d.min_positions) + " are needed for " + FormatG(c.target.min_redundancy, 3) +
                      " times as many residuals as the " + std::to_string(p) + " free coefficients "
                      "(target.min_redundancy)");
  if (c.target.kind == DesignTargetKind::kAzimuthRms && !cand.has_azimuth())
    throw ConfigError(c.config_path + ": target.kind: azimuth_rms needs a model with both triads and candidates "
                      "away from vertical (inclination 5-175 deg)");

  // What all candidates together determine, and whether they meet the target.
  const std::vector<size_t> all = Indices(cand.size());
  const Eigen::MatrixXd everything = cand.Information(all, static_cast<double>(c.repeat));
  const SchedulePrediction best = cand.Predict(everything);
  if (!best.determined) {
    Identifiability id = AnalyseIdentifiability(everything, d.names);
    constexpr size_t kNamed = 4;
    if (id.directions.size() > kNamed) {
      const size_t more = id.directions.size() - kNamed;
      id.directions.resize(kNamed);
      id.directions.push_back("and " + std::to_string(more) + " more");
    }
    throw ConfigError(c.config_path + ": stand: no schedule of these " + std::to_string(cand.size()) +
                      " candidate positions can determine model '" + c.fit.model.plugin + "': " +
                      (id.directions.empty() ? std::string("the information is singular")
                                             : "undetermined direction " + Join(id.directions, "; ")) +
                      "; add positions that move it (other inclinations, toolfaces or azimuths) or fix it "
                      "(model.fixed)");
  }
  const TargetGap best_gap = Gap(best, d.target_sigma, c);
  // A subset never knows more than the whole set: if all the candidates
  // together miss the target, no schedule of them meets it.
  if (!best_gap.Met()) Unreachable(c, d, best, best_gap, "all " + std::to_string(cand.size()) + " candidate positions", true);

  // The search: the worst sigma/target, or for the AZIM target the mean
  // AZIM variance over coefficients scaled to what all candidates reach.
  const bool azimuth = c.target.kind == DesignTargetKind::kAzimuthRms;
  const DesignSearch search(cand, static_cast<double>(c.repeat),
                            azimuth ? std::vector<double>(best.sigma.data(), best.sigma.data() + p) : d.target_sigma,
                            azimuth ? DesignCriterion::kAzimuth : DesignCriterion::kWorstSigma, options.jobs);
  auto met = [&](const SchedulePrediction& pr) { return Gap(pr, d.target_sigma, c).Met(); };
  if (options.progress) options.progress(std::to_string(cand.size()) + " candidates prepared; adding positions");
  GreedyRun g = RunGreedy(search, cand, c, d, met, true, options.progress);
  if (g.curve.empty())
    throw ConfigError(c.config_path + ": target: no schedule of at most " + std::to_string(d.max_positions) +
                      " positions (stand.max_positions) found determines every coefficient; allow more positions");
  if (!g.met_at) {
    const DesignStep& last = g.curve.back();
    Unreachable(c, d, last.prediction, last.gap, std::to_string(d.max_positions) + " positions (stand.max_positions)",
                false);
  }
  d.greedy_positions = g.met_at;
  d.curve = std::move(g.curve);

  if (options.progress) options.progress("exchange refinement of " + std::to_string(g.met_at) + " positions");
  const std::vector<size_t> chosen = Refine(search, cand, c, d, g, met);
  d.prediction = cand.Predict(cand.Information(chosen, static_cast<double>(c.repeat)));
  d.gap = Gap(d.prediction, d.target_sigma, c);

  std::vector<StandAngles> at;
  std::vector<double> temps;
  for (size_t i : chosen) {
    at.push_back(c.candidates[i]);
    if (!c.candidate_temp_c.empty()) temps.push_back(c.candidate_temp_c[i]);
  }
  const std::vector<size_t> route = RoutePositions(at, temps, c.cost);
  for (size_t k : route) {
    d.order.push_back(chosen[k]);
    d.schedule.push_back(at[k]);
    if (!temps.empty()) d.schedule_temp_c.push_back(temps[k]);
  }
  d.change_cost = PathCost(d.schedule, Indices(d.schedule.size()), c.cost);
  if (!options.compare_path.empty())
    d.compared = CompareSchedule(c, plugins, cand, d, search, options.compare_path, options.jobs, options.progress);
  d.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return d;
}

}  // namespace incal
