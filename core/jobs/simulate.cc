#include "jobs/simulate.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <random>

#include <Eigen/Dense>
#include <yaml-cpp/yaml.h>

#include "base/errors.h"
#include "base/text_match.h"
#include "io/output_set.h"
#include "io/yaml_util.h"
#include "jobs/invert_triad.h"
#include "jobs/tumble_series.h"
#include "plugin_host/model.h"
#include "plugin_host/temperature_terms.h"

namespace incal {
namespace {

constexpr double kStandardGravity = 9.80665;

std::vector<StandAngles> MakeSchedule(const ScheduleSpec& s, std::mt19937_64& rng) {
  std::vector<StandAngles> out;
  if (s.kind == ScheduleKind::kGrid) {
    for (long k = 0; k < s.repeat; ++k)
      for (double inc : s.inc_deg)
        for (double azi : s.azi_deg)
          for (double tf : s.tf_deg) out.push_back({inc, tf, azi});
  } else if (s.kind == ScheduleKind::kFile) {
    for (long k = 0; k < s.repeat; ++k) out.insert(out.end(), s.positions.begin(), s.positions.end());
  } else {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (long i = 0; i < s.count; ++i)
      out.push_back({Rad2Deg(std::acos(1.0 - 2.0 * u(rng))), 360.0 * u(rng), 360.0 * u(rng)});
  }
  return out;
}

// RMS over stations of |d output / d p_i| at p, per coefficient: how much a
// unit of each coefficient moves the corrected vectors, whatever its unit.
std::vector<double> CoefficientEffect(const Model& m, const std::vector<double>& p, const std::vector<double>& raw_g,
                                      const std::vector<double>& raw_b, size_t n) {
  std::vector<double> effect(p.size(), 0.0);
  for (int t : {INCAL_TRIAD_GRAVITY, INCAL_TRIAD_MAGNETIC}) {
    if (!m.UsesTriad(t) || n == 0) continue;
    const std::vector<size_t>& cols = m.columns(t);
    std::vector<double> out(3 * n), jac(3 * n * cols.size());
    incal_model_eval q =
        TriadEvalRequest(t, n, (t == INCAL_TRIAD_GRAVITY ? raw_g : raw_b).data(), out.data(), jac.data());
    q.params = p.data();
    m.Evaluate(q);
    for (size_t k = 0; k < cols.size(); ++k) {
      double ss = 0;
      for (size_t row = 0; row < 3 * n; ++row) ss += jac[row * cols.size() + k] * jac[row * cols.size() + k];
      effect[cols[k]] = std::sqrt(ss / n);
    }
  }
  return effect;
}

// One standard normal distribution for all of the truth: it keeps a second
// value between draws, so the draws depend on it being the same one.
struct NormalDraw {
  std::mt19937_64& rng;
  std::normal_distribution<double> n01{0.0, 1.0};
  double operator()() { return n01(rng); }
};

// One draw per base coefficient, by kind, around the nominal (in order, so
// the truth of one does not shift another's draw). effect: CoefficientEffect.
std::vector<double> DrawBase(const Model& m, const SimulationConfig& c, const std::vector<double>& nominal,
                             const std::vector<double>& effect, NormalDraw& normal) {
  const double sg = 1.0 / c.raw_per_unit_g, sb = 1.0 / c.raw_per_unit_b;
  const double accel_bias = c.draw.accel_bias_ms2 * c.reference.gravity / kStandardGravity;
  const double angle = Deg2Rad(c.draw.angle_deg);
  std::vector<double> p(nominal.size());
  for (size_t i = 0; i < p.size(); ++i) {
    const bool grav = m.group(i) == INCAL_GROUP_GRAVITY;
    const double ppm = (grav ? c.draw.accel_scale_ppm : c.draw.mag_scale_ppm) * 1e-6;
    const double z = normal();  // drawn for every coefficient
    if (m.group(i) == INCAL_GROUP_RATE) {  // the gyro: its own magnitudes, its raw unit
      switch (m.kind(i)) {
        case INCAL_KIND_SCALE: p[i] = (1.0 + c.draw.gyro_scale_ppm * 1e-6 * z) / c.raw_per_unit_w; break;
        case INCAL_KIND_BIAS: p[i] = c.draw.gyro_bias_rad_s * z; break;
        case INCAL_KIND_ANGLE: p[i] = angle * z; break;
        default: p[i] = nominal[i]; break;
      }
      continue;
    }
    switch (m.kind(i)) {
      case INCAL_KIND_SCALE: p[i] = nominal[i] * (1.0 + ppm * z); break;
      case INCAL_KIND_BIAS: p[i] = (grav ? accel_bias : c.draw.mag_bias_nT) * z; break;
      case INCAL_KIND_ANGLE: p[i] = angle * z; break;
      case INCAL_KIND_NONLINEAR: {
        const double total = grav ? c.reference.gravity : c.reference.field_nT;
        p[i] = effect[i] > 0 ? c.draw.nonlinear_ppm * 1e-6 * total / effect[i] * z : 0.0;
        break;
      }
      case INCAL_KIND_MATRIX:
        p[i] = nominal[i] != 0 ? nominal[i] * (1.0 + ppm * z) : angle * z * (grav ? sg : sb);
        break;
      default: p[i] = nominal[i]; break;
    }
  }
  return p;
}

// The temperature terms, drawn per kind like the base coefficients and
// appended to *p: order 1, then each higher order at a fiftieth.
void DrawTemperatureTerms(const Model& m, const SimulationConfig& c, const std::vector<double>& nominal,
                          NormalDraw& normal, std::vector<double>* p) {
  const double sg = 1.0 / c.raw_per_unit_g, sb = 1.0 / c.raw_per_unit_b;
  const TemperatureProfile& tp = c.temperature;
  for (int k = 1; k <= tp.order; ++k) {
    const double per = k == 1 ? 1.0 : 1.0 / 50.0;
    for (size_t i = 0; i < nominal.size(); ++i) {
      const bool grav = m.group(i) == INCAL_GROUP_GRAVITY;
      const double z = normal();
      double v = 0;
      switch (m.kind(i)) {
        case INCAL_KIND_SCALE: v = nominal[i] * tp.scale_ppm_per_c * 1e-6 * z; break;
        case INCAL_KIND_BIAS:
          v = (grav ? tp.accel_bias_ms2_per_c * c.reference.gravity / kStandardGravity : tp.mag_bias_nT_per_c) * z;
          break;
        case INCAL_KIND_ANGLE: v = Deg2Rad(tp.angle_deg_per_c) * z; break;
        case INCAL_KIND_MATRIX:
          v = nominal[i] != 0 ? nominal[i] * tp.scale_ppm_per_c * 1e-6 * z
                              : Deg2Rad(tp.angle_deg_per_c) * z * (grav ? sg : sb);
          break;
        default: break;
      }
      p->push_back(per * v);
    }
  }
}

// ideal_g / ideal_b: raw readings of a perfect tool, to size the
// nonlinear terms (their effect is nonlinear_ppm of the triad's total).
// truth.values then replace drawn values by name.
std::vector<double> DrawTruth(const Model& m, const SimulationConfig& c, std::mt19937_64& rng,
                              const std::vector<double>& ideal_g, const std::vector<double>& ideal_b, size_t n) {
  const std::vector<double> nominal = m.Nominal(1.0 / c.raw_per_unit_g, 1.0 / c.raw_per_unit_b);
  NormalDraw draw{rng};
  std::vector<double> p = DrawBase(m, c, nominal, CoefficientEffect(m, nominal, ideal_g, ideal_b, n), draw);
  DrawTemperatureTerms(m, c, nominal, draw, &p);
  const std::vector<std::string> names = TemperatureTerms::Names(m.parameter_names(), c.temperature.order);
  for (const auto& kv : c.values) {
    auto it = std::find(names.begin(), names.end(), kv.first);
    if (it == names.end()) {
      const std::string close = ClosestMatch(kv.first, names);
      throw ConfigError(c.config_path + ": truth.values." + kv.first + ": not a coefficient of model '" + m.name() +
                        "'" + (close.empty() ? "" : "; did you mean '" + close + "'?"));
    }
    p[it - names.begin()] = kv.second;
  }
  return p;
}

void CheckSimulationSize(const SimulationConfig& c) {
  // The size is known before anything is allocated: refuse what cannot fit.
  const ScheduleSpec& sc = c.schedule;
  const double stations =
      (sc.kind == ScheduleKind::kGrid     ? double(sc.inc_deg.size()) * sc.tf_deg.size() * sc.azi_deg.size() * sc.repeat
       : sc.kind == ScheduleKind::kFile   ? double(sc.positions.size()) * sc.repeat
       : sc.kind == ScheduleKind::kTumble ? (sc.init_s + double(sc.poses) * (sc.motion_s + sc.still_s)) * sc.rate_hz
                                          : double(sc.count)) *
      std::max<size_t>(1, c.temperature.values_c.size());
  if (stations > kMaxSimulatedStations)
    throw ConfigError(c.config_path + ": schedule: would make " + std::to_string(static_cast<long long>(stations)) +
                      " stations (about " + std::to_string(static_cast<long long>(stations * 400 / 1e9)) +
                      " GB while simulating); the limit is " + std::to_string(kMaxSimulatedStations) +
                      ": reduce schedule.count, repeat, the grid or temperature.values_c");
}

}  // namespace

void CheckSimulationConfig(const SimulationConfig& c, const PluginRegistry& plugins) {
  Model(plugins.Find(INCAL_PLUGIN_MODEL, c.model.plugin, c.config_path + ": model.plugin"), c.model.options,
        c.config_path + ": model.options");
  CheckSimulationSize(c);
}

namespace {

// The recorded stand positions (the schedule, repeated per temperature) and
// the dataset's stations, named S0001...
void ScheduleStations(const SimulationConfig& c, const Model& model, std::mt19937_64& rng, Dataset* d) {
  std::vector<StandAngles> recorded = MakeSchedule(c.schedule, rng);
  std::vector<double> temps;
  for (long k = 0; k < c.schedule.repeat && !c.schedule.temp_c.empty(); ++k)
    temps.insert(temps.end(), c.schedule.temp_c.begin(), c.schedule.temp_c.end());
  if (!c.temperature.values_c.empty()) {
    const size_t per = recorded.size();
    std::vector<StandAngles> all;
    for (double t : c.temperature.values_c) {
      all.insert(all.end(), recorded.begin(), recorded.begin() + per);
      temps.insert(temps.end(), per, t);
    }
    recorded = all;
  }
  const size_t n = recorded.size();
  if (static_cast<size_t>(c.outliers) > n)
    throw ConfigError(c.config_path + ": outliers.count: " + std::to_string(c.outliers) + " exceeds the " +
                      std::to_string(n) + " stations of the schedule");
  d->path = (std::filesystem::path(c.output_dir) / c.output_file).string();
  d->has_angles = true;
  d->has_gravity = model.UsesTriad(INCAL_TRIAD_GRAVITY);
  d->has_magnetic = model.UsesTriad(INCAL_TRIAD_MAGNETIC);
  d->angles = recorded;
  d->has_temp = !temps.empty();
  d->temp = temps;
  char id[32];
  for (size_t s = 0; s < n; ++s) {
    std::snprintf(id, sizeof id, "S%04zu", s + 1);
    d->station.push_back(id);
    d->line.push_back(static_cast<uint32_t>(s + 2));
  }
}

// Actual positions: stand-setting noise, then gross offsets for outliers
// (whose stations go to *outlier_stations).
std::vector<StandAngles> ActualPositions(const SimulationConfig& c, const Dataset& d, std::mt19937_64& rng,
                                         std::normal_distribution<double>& n01,
                                         std::vector<std::string>* outlier_stations) {
  const size_t n = d.size();
  std::vector<StandAngles> actual = d.angles;
  for (auto& a : actual) {
    a.inc_deg += c.noise_stand_deg * n01(rng);
    a.tf_deg += c.noise_stand_deg * n01(rng);
    a.azi_deg += c.noise_stand_deg * n01(rng);
  }
  std::vector<size_t> order(n);
  for (size_t i = 0; i < n; ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), rng);
  for (long k = 0; k < c.outliers; ++k) {
    actual[order[k]].tf_deg += c.outlier_tf_deg;
    actual[order[k]].inc_deg += c.outlier_inc_deg;
    outlier_stations->push_back(d.station[order[k]]);
  }
  return actual;
}

// The true corrected vectors at the actual positions, with sensor noise.
void TrueVectors(const SimulationConfig& c, const std::vector<StandAngles>& actual, std::mt19937_64& rng,
                 std::normal_distribution<double>& n01, std::vector<double>* tg, std::vector<double>* tb) {
  const size_t n = actual.size();
  tg->resize(3 * n);
  tb->resize(3 * n);
  for (size_t s = 0; s < n; ++s) {
    const Eigen::Vector3d g = ForwardGravity(actual[s], c.reference);
    const Eigen::Vector3d b = ForwardMagnetic(actual[s], c.reference);
    for (int k = 0; k < 3; ++k) {
      (*tg)[3 * s + k] = g[k] + c.noise_g * n01(rng);
      (*tb)[3 * s + k] = b[k] + c.noise_b * n01(rng);
    }
  }
}

// Data-derived constants (normalisations) must be those a fit will derive
// from the generated data. They are first taken from ideal readings, then
// the truth is drawn (always from the same random state, so only the
// constants it scales with change), the data generated and the constants
// derived again, until they no longer change.
// ideal_g, ideal_b: the readings of a perfect tool (tg and tb in raw units).
void SettleTruth(const SimulationConfig& c, Model& model, const TemperatureTerms* temperature,
                 const std::mt19937_64& draw_state, const std::vector<double>& tg, const std::vector<double>& tb,
                 const std::vector<double>& ideal_g, const std::vector<double>& ideal_b, Simulation* sim) {
  Dataset& d = sim->data;
  const size_t n = d.size();
  for (int pass = 0;; ++pass) {
    std::mt19937_64 draw_rng = draw_state;
    sim->truth = DrawTruth(model, c, draw_rng, ideal_g, ideal_b, n);
    std::vector<double> per_station(n * model.num_parameters());
    StationCoefficients(temperature, sim->truth.data(), model.num_parameters(), nullptr, 0, n, per_station.data());
    if (d.has_gravity) InvertTriad(model, per_station, INCAL_TRIAD_GRAVITY, tg, c.raw_per_unit_g, c.config_path, &d.raw_g);
    if (d.has_magnetic) InvertTriad(model, per_station, INCAL_TRIAD_MAGNETIC, tb, c.raw_per_unit_b, c.config_path, &d.raw_b);
    if (model.constant_names().empty()) break;
    const std::vector<double> used = model.constants();
    model.Prepare(d.has_gravity ? d.raw_g.data() : nullptr, d.has_magnetic ? d.raw_b.data() : nullptr, n);
    const std::vector<double> derived = model.constants();
    double change = 0;
    for (size_t i = 0; i < used.size(); ++i) change = std::max(change, std::fabs(derived[i] / used[i] - 1.0));
    if (change < 1e-14) break;
    if (pass == 20)
      throw ConfigError(c.config_path + ": model: the data-derived constants of model '" + model.name() +
                        "' do not settle over the simulated data (relative change " + std::to_string(change) +
                        "); the truth or the schedule makes them depend on themselves");
  }
}


// A tumble (schedule kind tumble): the truth drawn first, then the poses,
// turns and noise (jobs/tumble_series.h). No magnetometer: the series has
// accelerometer and rate columns.
Simulation SimulateTumbleSeries(const SimulationConfig& c, Model& model) {
  if (!model.UsesTriad(INCAL_TRIAD_GRAVITY) || !model.UsesTriad(INCAL_TRIAD_RATE))
    throw ConfigError(c.config_path + ": schedule.kind: tumble needs a model of the accelerometer and the rate triad; "
                      "model '" + model.name() + "' has no rate triad (linear21 has it with options: {rate: true})");
  if (c.temperature.order > 0 || !c.temperature.values_c.empty())
    throw ConfigError(c.config_path + ": temperature: a tumble is simulated at one temperature");
  std::mt19937_64 rng(c.seed);
  Simulation sim;
  sim.truth = DrawTruth(model, c, rng, {}, {}, 0);
  sim.names = model.parameter_names();
  TumbleSpec spec;
  const ScheduleSpec& sc = c.schedule;
  spec.poses = static_cast<size_t>(sc.poses), spec.rate_hz = sc.rate_hz, spec.init_s = sc.init_s;
  spec.still_s = sc.still_s, spec.motion_s = sc.motion_s;
  spec.turn_min_deg = sc.turn_min_deg, spec.turn_max_deg = sc.turn_max_deg;
  spec.gravity = c.reference.gravity, spec.noise_g = c.noise_g, spec.noise_w = c.noise_w;
  spec.raw_per_unit_g = c.raw_per_unit_g, spec.raw_per_unit_w = c.raw_per_unit_w;
  sim.data = SimulateTumble(model, sim.truth, spec, rng, c.config_path);
  sim.constant_names = model.constant_names();
  sim.constants = model.constants();
  return sim;
}

}  // namespace

// The random draws come in one order, whatever changes around them: the
// schedule, the stand noise, the outliers, the sensor noise, then the
// truth (from a copy of the state after them).
Simulation Simulate(const SimulationConfig& c, const PluginRegistry& plugins) {
  Model model(plugins.Find(INCAL_PLUGIN_MODEL, c.model.plugin, c.config_path + ": model.plugin"), c.model.options,
              c.config_path + ": model.options");
  CheckSimulationSize(c);
  if (c.schedule.kind == ScheduleKind::kTumble) return SimulateTumbleSeries(c, model);
  std::mt19937_64 rng(c.seed);
  std::normal_distribution<double> n01(0.0, 1.0);  // one object: it keeps the second value of each pair it draws
  Simulation sim;
  Dataset& d = sim.data;
  ScheduleStations(c, model, rng, &d);
  const std::vector<StandAngles> actual = ActualPositions(c, d, rng, n01, &sim.outlier_stations);
  std::vector<double> tg, tb;
  TrueVectors(c, actual, rng, n01, &tg, &tb);
  std::vector<double> ideal_g(3 * d.size()), ideal_b(3 * d.size());
  for (size_t i = 0; i < 3 * d.size(); ++i) {
    ideal_g[i] = tg[i] * c.raw_per_unit_g;
    ideal_b[i] = tb[i] * c.raw_per_unit_b;
  }
  model.Prepare(d.has_gravity ? ideal_g.data() : nullptr, d.has_magnetic ? ideal_b.data() : nullptr, d.size());
  if (c.temperature.order > 0 && d.temp.empty())
    throw ConfigError(c.config_path + ": temperature.order: needs temperature.values_c (or a schedule file with a temp column)");
  std::unique_ptr<TemperatureTerms> temperature;
  if (c.temperature.order > 0)
    temperature = std::make_unique<TemperatureTerms>(TemperatureSpec{c.temperature.order, c.temperature.reference_c},
                                                     d.temp, model.num_parameters());
  sim.names = TemperatureTerms::Names(model.parameter_names(), c.temperature.order);
  SettleTruth(c, model, temperature.get(), rng, tg, tb, ideal_g, ideal_b, &sim);
  sim.constant_names = model.constant_names();
  sim.constants = model.constants();
  return sim;
}

std::string SimulationCsv(const Dataset& d) {
  if (d.has_rate) return TumbleCsv(d);
  std::string out = "station,inc,tf,azi";
  if (d.has_temp) out += ",temp";
  if (d.has_gravity) out += ",gx,gy,gz";
  if (d.has_magnetic) out += ",bx,by,bz";
  out += "\n";
  char buf[64];
  for (size_t s = 0; s < d.size(); ++s) {
    out += d.station[s];
    std::snprintf(buf, sizeof buf, ",%.10g,%.10g,%.10g", d.angles[s].inc_deg, d.angles[s].tf_deg, d.angles[s].azi_deg);
    out += buf;
    if (d.has_temp) {
      std::snprintf(buf, sizeof buf, ",%.10g", d.temp[s]);
      out += buf;
    }
    for (int t = 0; t < 2; ++t) {
      if (!(t == 0 ? d.has_gravity : d.has_magnetic)) continue;
      const std::vector<double>& raw = t == 0 ? d.raw_g : d.raw_b;
      for (int k = 0; k < 3; ++k) {
        std::snprintf(buf, sizeof buf, ",%.15g", raw[3 * s + k]);
        out += buf;
      }
    }
    out += "\n";
  }
  return out;
}

void WriteSimulation(const SimulationConfig& c, const Simulation& sim) {
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << YAML::Comment("incal simulate: the true coefficients behind " + c.output_file) << YAML::BeginMap;
  e << YAML::Key << "dataset" << YAML::Value << c.output_file;
  e << YAML::Key << "seed" << YAML::Value << c.seed;
  e << YAML::Key << "model" << YAML::Value << YAML::BeginMap << YAML::Key << "plugin" << YAML::Value << c.model.plugin;
  e << YAML::Key << "options" << YAML::Value << YAML::BeginMap;
  for (const auto& o : c.model.options) e << YAML::Key << o.first << YAML::Value << o.second;
  e << YAML::EndMap << YAML::EndMap;
  const bool tumble = c.schedule.kind == ScheduleKind::kTumble;  // gravity and rates, no magnetometer
  e << YAML::Key << "reference" << YAML::Value << YAML::BeginMap << YAML::Key << "gravity" << YAML::Value
    << c.reference.gravity;
  if (!tumble)
    e << YAML::Key << "field_nT" << YAML::Value << c.reference.field_nT << YAML::Key << "dip_deg" << YAML::Value
      << c.reference.dip_deg;
  e << YAML::EndMap;
  e << YAML::Key << "raw_per_unit" << YAML::Value << YAML::BeginMap << YAML::Key << "gravity" << YAML::Value
    << c.raw_per_unit_g << YAML::Key << (tumble ? "rate" : "magnetic") << YAML::Value
    << (tumble ? c.raw_per_unit_w : c.raw_per_unit_b) << YAML::EndMap;
  e << YAML::Key << "noise" << YAML::Value << YAML::BeginMap << YAML::Key << "gravity" << YAML::Value << c.noise_g;
  if (tumble)
    e << YAML::Key << "rate" << YAML::Value << c.noise_w;
  else
    e << YAML::Key << "magnetic" << YAML::Value << c.noise_b << YAML::Key << "stand_deg" << YAML::Value
      << c.noise_stand_deg;
  e << YAML::EndMap;
  if (c.temperature.order > 0)
    e << YAML::Key << "temperature" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "order"
      << YAML::Value << c.temperature.order << YAML::Key << "reference_c" << YAML::Value << c.temperature.reference_c
      << YAML::EndMap;
  e << YAML::Key << "constants" << YAML::Value << YAML::BeginMap;
  for (size_t i = 0; i < sim.constant_names.size(); ++i) e << YAML::Key << sim.constant_names[i] << YAML::Value << sim.constants[i];
  e << YAML::EndMap;
  e << YAML::Key << "parameters" << YAML::Value << YAML::BeginMap;
  for (size_t i = 0; i < sim.names.size(); ++i) e << YAML::Key << sim.names[i] << YAML::Value << sim.truth[i];
  e << YAML::EndMap;
  e << YAML::Key << "outliers" << YAML::Value << YAML::Flow << sim.outlier_stations;
  e << YAML::EndMap;
  // Each file atomically; truth.yaml last, so a dataset without its truth
  // is the only partial state a kill can leave.
  WriteFileAtomically((std::filesystem::path(c.output_dir) / c.output_file).string(), SimulationCsv(sim.data));
  WriteFileAtomically((std::filesystem::path(c.output_dir) / "truth.yaml").string(), std::string(e.c_str()) + "\n");
}

}  // namespace incal
