// The rate triad's time-series fit. Sequential, as imu_tk does it: the
// gravity directions come from the accelerometer already fitted on the
// still intervals, so an error of the gyro cannot leak into the
// accelerometer's coefficients (docs/gyroscopes.md, "Sequential").
#include "fit/rate_series_fit.h"

#include <chrono>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

#include "base/errors.h"
#include "base/number_text.h"
#include "base/warnings.h"
#include "fit/fit_stages.h"
#include "fit/rate_series_covariance.h"
#include "geometry/earth_rate.h"
#include "geometry/rate_integration.h"
#include "plugin_host/solver.h"
#include "problem/rate_motion_problem.h"

namespace incal {
namespace {

constexpr double kDeg = 180.0 / M_PI;
// Largest rotation within one sample step: the integrator's midpoint cubic
// is accurate to (w dt)^4, about 1e-4 of the step's angle at 0.1 rad.
constexpr double kMaxStepRad = 0.1;

std::string Lines(const Dataset& d, size_t first, size_t last) {
  return d.path + ":" + std::to_string(d.line[first]) + "-" + std::to_string(d.line[last]);
}

// Each interval's corrected gravity direction: the accelerometer fit's
// correction of the interval's mean reading.
std::vector<Eigen::Vector3d> Directions(const Model& model, const std::vector<double>& params, const Dataset& series,
                                        const std::vector<StaticInterval>& intervals) {
  std::vector<double> raw(3 * intervals.size(), 0.0), out(raw.size());
  for (size_t k = 0; k < intervals.size(); ++k) {
    const StaticInterval& iv = intervals[k];
    for (size_t s = iv.first; s <= iv.last; ++s)
      for (int i = 0; i < 3; ++i) raw[3 * k + i] += series.raw_g[3 * s + i] / static_cast<double>(iv.samples());
  }
  incal_model_eval req = TriadEvalRequest(INCAL_TRIAD_GRAVITY, intervals.size(), raw.data(), out.data());
  req.params = params.data();
  model.Evaluate(req);
  std::vector<Eigen::Vector3d> down;
  for (size_t k = 0; k < intervals.size(); ++k) down.push_back(Eigen::Vector3d(&out[3 * k]).normalized());
  return down;
}

// The bias from the first init_s seconds (or the first still interval).
// *mean_variance: the variance of that mean per axis (the samples'
// scatter over their count: white noise assumed).
Eigen::Vector3d InitialBias(const Dataset& series, const StaticSpec& spec, const std::vector<StaticInterval>& iv,
                            RateSeriesResult* out, Eigen::Vector3d* mean_variance) {
  size_t first = 0, last = 0;
  if (spec.init_s > 0) {
    while (last + 1 < series.size() && series.time[last + 1] - series.time[0] <= spec.init_s) ++last;
  } else {
    first = iv.front().first, last = iv.front().last;
  }
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (size_t s = first; s <= last; ++s) b += Eigen::Vector3d(&series.raw_w[3 * s]);
  out->bias_samples = last - first + 1;
  out->bias_period_s = series.time[last] - series.time[first];
  const double n = static_cast<double>(out->bias_samples);
  b /= n;
  Eigen::Vector3d ss = Eigen::Vector3d::Zero();
  for (size_t s = first; s <= last; ++s) ss += (Eigen::Vector3d(&series.raw_w[3 * s]) - b).cwiseAbs2();
  *mean_variance = n > 1 ? Eigen::Vector3d(ss / (n - 1) / n) : Eigen::Vector3d::Zero();
  return b;
}

// 1/2 sum |r|^2 at a coefficient vector.
double Cost(const RateMotionProblem& problem, const std::vector<double>& x) {
  std::vector<double> r(problem.num_residuals());
  problem.Residuals(x.data(), r.data());
  double c = 0;
  for (double v : r) c += 0.5 * v * v;
  return c;
}

// The uniform scale to start from: the data give a lower bound (a motion
// turns gravity by at most the integrated |w|); the best of a geometric
// grid above it, refined by golden section.
double StartScale(const std::vector<double>& raw, const Dataset& series, const std::vector<RateMotion>& motions,
                  const std::vector<Eigen::Vector3d>& down, const std::function<double(double)>& cost) {
  double turned = 0, integrated = 0;
  for (size_t k = 0; k < motions.size(); ++k) {
    turned += std::acos(std::clamp(down[k].dot(down[k + 1]), -1.0, 1.0));
    for (size_t s = motions[k].first; s < motions[k].last; ++s)
      integrated += Eigen::Vector3d(&raw[3 * s]).norm() * (series.time[s + 1] - series.time[s]);
  }
  if (!(integrated > 0) || !(turned > 0)) return 1.0;
  const double lo = turned / integrated;
  // Nine points up to 8 times the bound, a factor 1.3 apart: the solver
  // takes it from the best (measured on the Xsens recording and the
  // simulated tumbles, docs/gyroscopes.md).
  double best = lo, best_cost = std::numeric_limits<double>::infinity();
  const double ratio = std::pow(8.0, 1.0 / 8);
  for (int i = 0, rising = 0; i <= 8 && rising < 2; ++i) {  // past the minimum once it rose twice
    const double s = lo * std::pow(ratio, i), c = cost(s);
    if (c < best_cost) best_cost = c, best = s, rising = 0;
    else ++rising;
  }
  return best;
}


// The motions between consecutive intervals, checked against how long the
// integration may run.
std::vector<RateMotion> Motions(const Dataset& series, const std::vector<StaticInterval>& intervals,
                                const std::vector<Eigen::Vector3d>& down, const StaticSpec& spec) {
  std::vector<RateMotion> motions;
  for (size_t k = 0; k + 1 < intervals.size(); ++k) {
    RateMotion m;
    m.first = intervals[k].last, m.last = intervals[k + 1].first;
    m.down_from = down[k], m.down_to = down[k + 1];
    const double duration = series.time[m.last] - series.time[m.first];
    if (duration > spec.max_motion_s)
      throw DataError(Lines(series, m.first, m.last) + ": the motion between still intervals " + std::to_string(k + 1) +
                      " and " + std::to_string(k + 2) + " lasts " + FormatG(duration, 4) +
                      " s, longer than dataset.static.max_motion_s (" + FormatG(spec.max_motion_s, 4) +
                      " s): a gyro's bias error grows with the time integrated; raise the limit if the gyro allows it");
    motions.push_back(m);
  }
  return motions;
}

// The integrator follows a motion only while each sample step turns by at
// most kMaxStepRad: checked at the fitted coefficients, naming the row.
void CheckSteps(const Model& model, const std::vector<double>& params, const Dataset& series,
                const std::vector<double>& raw, const std::vector<RateMotion>& motions) {
  std::vector<double> w;
  for (const RateMotion& m : motions) {
    const size_t n = m.last - m.first + 1;
    w.resize(3 * n);
    incal_model_eval q = RateEvalRequest(n, raw.data() + 3 * m.first, w.data());
    q.params = params.data();
    model.Evaluate(q);
    for (size_t i = 0; i + 1 < n; ++i) {
      const double dt = series.time[m.first + i + 1] - series.time[m.first + i];
      const double turn = Eigen::Vector3d(&w[3 * i]).norm() * dt;
      if (turn > kMaxStepRad)
        throw DataError(series.Where(m.first + i) + ": the tool turns by " + FormatG(turn, 3) +
                        " rad in one sample step; the integrator (4th order) is accurate to about 1e-4 of a step "
                        "of at most " + FormatG(kMaxStepRad, 2) + " rad: sample faster or turn slower");
    }
  }
}

// The solve, with the fit's stop request and its cost history.
incal_solve_summary SolveRates(const FitConfig& config, const PluginRegistry& plugins, const RateMotionProblem& problem,
                               std::vector<double>* x, RateSeriesResult* out) {
  const std::unique_ptr<Solver> solver = MakeSolver(config, plugins);
  SolveContext ctx;
  int iterations = 0;
  ctx.on_iteration = [&](int iteration, double) {
    iterations = iteration;
    return config.stop_requested && config.stop_requested() ? 1 : 0;
  };
  const incal_problem cp = problem.CProblem(&ctx);
  const incal_solve_summary sum = solver->Solve(cp, x->data());
  if (config.stop_requested && config.stop_requested()) throw Interrupted();
  out->iterations = sum.iterations > 0 ? sum.iterations : iterations;
  out->solver_message = sum.message;
  if (!ctx.LastError().empty()) out->solver_message += " (last evaluation error: " + ctx.LastError() + ")";
  return sum;
}

// Each motion's report, and the RMS of the end-of-motion errors.
void ReportMotions(const Dataset& series, const std::vector<RateMotion>& motions, const std::vector<double>& res0,
                   const Eigen::VectorXd& res, RateSeriesResult* out) {
  const size_t M = motions.size();
  // |d_to - v| for unit vectors is 2 sin(angle / 2).
  auto angle = [](const double* v) { return kDeg * 2 * std::asin(std::min(1.0, Eigen::Vector3d(v).norm() / 2)); };
  for (size_t k = 0; k < M; ++k) {
    RateMotionReport m;
    m.from_interval = k + 1;
    m.first_line = series.line[motions[k].first], m.last_line = series.line[motions[k].last];
    m.duration_s = series.time[motions[k].last] - series.time[motions[k].first];
    m.turn_deg = kDeg * std::acos(std::clamp(motions[k].down_from.dot(motions[k].down_to), -1.0, 1.0));
    m.residual_before_deg = angle(&res0[3 * k]);
    m.residual_deg = angle(&res[3 * k]);
    out->rms_before_deg += m.residual_before_deg * m.residual_before_deg / static_cast<double>(M);
    out->rms_deg += m.residual_deg * m.residual_deg / static_cast<double>(M);
    out->motions.push_back(m);
  }
  out->rms_before_deg = std::sqrt(out->rms_before_deg), out->rms_deg = std::sqrt(out->rms_deg);
}

// The invariant at rest: a calibrated gyro that is still reads Earth's
// rate, |W| = Omega, whatever its attitude. The RMS over the intervals of
// |mean W| - Omega through the fitted coefficients, deg/h.
double RestRmsDegPerHour(const Model& model, const std::vector<double>& params, const Dataset& series,
                         const std::vector<StaticInterval>& intervals) {
  std::vector<double> mean(3 * intervals.size(), 0.0), w(3 * intervals.size());
  for (size_t k = 0; k < intervals.size(); ++k)
    for (size_t j = intervals[k].first; j <= intervals[k].last; ++j)
      for (int i = 0; i < 3; ++i) mean[3 * k + i] += series.raw_w[3 * j + i] / static_cast<double>(intervals[k].samples());
  incal_model_eval q = RateEvalRequest(intervals.size(), mean.data(), w.data());
  q.params = params.data();
  model.Evaluate(q);
  double ss = 0;
  for (size_t k = 0; k < intervals.size(); ++k) {
    const double d = Eigen::Vector3d(&w[3 * k]).norm() - kEarthRateRadPerS;
    ss += d * d;
  }
  return std::sqrt(ss / static_cast<double>(intervals.size())) * kDeg * 3600;
}

// Into the fit's result: the model that corrects the rate triad too, its
// coefficients with sigmas, and the stage's verdict when it is worse.
void IntoResult(std::shared_ptr<Model> model, const std::vector<double>& full, const RateCovariance& cov,
                const incal_solve_summary& sum, const RateSeriesResult& out, FitResult* r) {
  const std::vector<size_t>& cols = model->columns(INCAL_TRIAD_RATE);
  model->RestrictTriads(r->model->triads() | INCAL_TRIAD_BIT(INCAL_TRIAD_RATE));
  model->SetConstants(r->model->constants());
  r->model = model;
  r->prepared.triads |= INCAL_TRIAD_BIT(INCAL_TRIAD_RATE);
  r->assessment.final_params = full;
  auto is_rate = [&](const std::string& name) {
    return std::any_of(cols.begin(), cols.end(), [&](size_t c) { return model->parameter_names()[c] == name; });
  };
  for (CoefficientReport& c : r->coefficients) {
    if (!is_rate(c.name)) continue;
    const size_t i = static_cast<size_t>(
        std::find(model->parameter_names().begin(), model->parameter_names().end(), c.name) -
        model->parameter_names().begin());
    c.value = full[i];
    c.unused = c.fixed = false;
    c.sigma.reset();
    if (cov.full_rank) c.sigma = cov.sigma[i];
  }
  auto& unused = r->prepared.unused;
  unused.erase(std::remove_if(unused.begin(), unused.end(), is_rate), unused.end());
  const bool converged = sum.status == INCAL_SOLVE_CONVERGED;
  if (r->status != FitStatus::kConverged || (converged && cov.full_rank)) return;
  r->status = converged ? FitStatus::kFailed : FitStatus::kNotConverged;
  r->status_message = !cov.full_rank ? "the rate triad's motions do not determine its coefficients (the weakest "
                                       "direction is mostly " + cov.weakest + "): the motions must turn about every axis"
                                     : "the rate triad's fit did not converge: " + out.solver_message;
}

}  // namespace

void FitRateSeries(const FitConfig& config, const PluginRegistry& plugins, const Dataset& series,
                   const std::vector<StaticInterval>& intervals, FitResult* r) {
  if (!series.has_rate) return;
  const auto t0 = std::chrono::steady_clock::now();
  std::shared_ptr<Model> model = MakeModel(config, plugins);
  if (!model->UsesTriad(INCAL_TRIAD_RATE)) {
    Warn(series.path + ": the rate columns (wx, wy, wz) are not fitted: model '" + model->name() +
         "' does not correct a rate triad (linear21 does with options: {rate: true})");
    return;
  }
  if (!series.has_gravity)
    throw DataError(series.path + ": the rate triad's time-series fit needs the accelerometer (gx, gy, gz) to see "
                    "each still interval's gravity direction");
  const StaticSpec& spec = config.static_intervals;
  auto out = std::make_shared<RateSeriesResult>();
  out->bias = spec.rate_bias_fitted ? "fitted" : "initial_period";
  if (intervals.size() < 2) throw DataError(series.path + ": the rate triad needs at least two still intervals");
  const std::vector<Eigen::Vector3d> down = Directions(*r->model, r->assessment.final_params, series, intervals);
  const std::vector<RateMotion> motions = Motions(series, intervals, down, spec);
  const std::vector<size_t>& cols = model->columns(INCAL_TRIAD_RATE);
  const size_t C = cols.size();
  if (2 * motions.size() < C + 2)
    throw DataError(series.path + ": " + std::to_string(motions.size()) + " motions between still intervals see " +
                    std::to_string(2 * motions.size()) + " independent turn components for " + std::to_string(C) +
                    " rate coefficients; more still intervals are needed (at least " + std::to_string((C + 3) / 2 + 1) +
                    ")");

  // The raw rates the fit sees: with the bias of the initial period taken off.
  Eigen::Vector3d b0_variance;
  const Eigen::Vector3d b0 = InitialBias(series, spec, intervals, out.get(), &b0_variance);
  std::vector<double> raw = series.raw_w;
  for (size_t s = 0; s < series.size(); ++s)
    for (int i = 0; i < 3; ++i) raw[3 * s + i] -= b0[i];

  // The coefficient vector: the accelerometer's fit, the rate triad nominal;
  // free: the rate columns (the bias only when fitted).
  std::vector<double> p = r->assessment.final_params;
  p.resize(model->num_parameters(), 0.0);
  const std::vector<double> nominal = model->Nominal(1.0, 1.0);
  for (size_t c : cols) p[c] = nominal[c];
  ParameterMap map = ParameterMap::AllFree(p);
  for (size_t i = 0; i < p.size(); ++i)
    if (std::find(cols.begin(), cols.end(), i) == cols.end()) map.Fix(i);
  if (!spec.rate_bias_fitted)
    for (size_t c : cols)
      if (model->kind(c) == INCAL_KIND_BIAS) map.Fix(c);
  // model.fixed: a rate coefficient by name, or the group `rate`, is held
  // at its start (the uniform start scale, zero angles, b0's bias).
  std::vector<bool> held(p.size(), false);
  for (const std::string& f : config.fixed)
    for (size_t c : cols)
      if (model->parameter_names()[c] == f || f == "rate") held[c] = true, map.Fix(c);
  if (map.num_free == 0) {
    Warn(series.path + ": model.fixed holds every rate coefficient: the rate triad is not fitted");
    return;
  }

  // A uniform start scale, chosen on a dozen of the motions spread over the
  // series: the start needs no precision the solver will not give.
  auto with_scale = [&](double s) {
    std::vector<double> q = p;
    for (size_t c : cols)
      if (model->kind(c) == INCAL_KIND_SCALE) q[c] = s;
    return q;
  };
  {
    std::vector<RateMotion> some;
    const size_t every = std::max<size_t>(1, motions.size() / 12);
    for (size_t k = 0; k < motions.size(); k += every) some.push_back(motions[k]);
    RateMotionProblem probe(*model, series.time.data(), raw.data(), some, map);
    probe.set_threads(config.threads);
    out->start_scale = StartScale(raw, series, motions, down, [&](double s) {
      ParameterMap m = map;
      m.base = with_scale(s);
      return Cost(probe, m.ToFree(m.base));
    });
  }
  map.base = with_scale(out->start_scale);
  RateMotionProblem problem(*model, series.time.data(), raw.data(), motions, map);
  problem.set_threads(config.threads);
  std::vector<double> x = map.ToFree(map.base);
  std::vector<double> res0(problem.num_residuals());  // at the start, for "before"
  problem.Residuals(x.data(), res0.data());
  for (double v : res0) out->cost_initial += 0.5 * v * v;

  const incal_solve_summary sum = SolveRates(config, plugins, problem, &x, out.get());
  std::vector<double> full = map.ToFull(x.data());
  CheckSteps(*model, full, series, raw, motions);

  // Residuals, noise and covariance at the solution. Two degrees of freedom
  // per motion, not three: the residual is the difference of two unit
  // vectors, so its noise lies in the plane normal to the direction (the
  // component along it is second order). Dividing by 3M would understate
  // the noise by sqrt(2/3) (the tumbles' z-scores had std 1.3 then).
  const size_t M = motions.size();
  Eigen::VectorXd res;
  MotionJacobian J;
  problem.Evaluate(x.data(), &res, &J);
  out->cost_final = 0.5 * res.squaredNorm();
  out->noise = std::sqrt(res.squaredNorm() / static_cast<double>(2 * M - problem.num_parameters()));
  const RateCovariance cov = RateSeriesCovariance(
      *model, map, J, out->noise, full, b0, spec.rate_bias_fitted ? nullptr : &b0_variance,
      [&](const ParameterMap& with_bias) {
        RateMotionProblem probe(*model, series.time.data(), raw.data(), motions, with_bias);
        probe.set_threads(config.threads);
        Eigen::VectorXd rb;
        MotionJacobian Jb;
        const std::vector<double> xb = with_bias.ToFree(full);
        probe.Evaluate(xb.data(), &rb, &Jb);
        return Jb;
      });
  for (size_t c : cols)  // the reported bias: B = B_fit - K b0
    if (model->kind(c) == INCAL_KIND_BIAS && model->axis(c) >= 0)
      full[c] -= full[RateScaleColumn(*model, model->axis(c))] * b0[model->axis(c)];

  ReportMotions(series, motions, res0, res, out.get());
  out->rest_rms_deg_h = RestRmsDegPerHour(*model, full, series, intervals);
  IntoResult(model, full, cov, sum, *out, r);
  for (CoefficientReport& c : r->coefficients)  // what model.fixed held: fixed, without a sigma
    for (size_t i : cols)
      if (held[i] && model->parameter_names()[i] == c.name) c.fixed = true, c.sigma.reset();
  out->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r->rate_series = out;
}

}  // namespace incal
