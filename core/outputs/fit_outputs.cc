#include "outputs/fit_outputs.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <future>

#include "base/csv_text.h"
#include "base/json_writer.h"
#include "base/number_text.h"
#include "base/ordered_blocks.h"
#include "base/utf8.h"
#include "incal/version.h"
#include "io/output_set.h"
#include "outputs/fit_report_html.h"
#include "outputs/rate_series_outputs.h"
#include "plugin_host/coefficient_units.h"

namespace incal {
namespace {

void WriteStats(JsonWriter& j, const SummaryStats& s) {
  j.BeginObject();
  j.Key("n").Value(s.n).Key("excluded").Value(s.excluded);
  if (s.n) {
    j.Key("mean").Value(s.mean).Key("std").Value(s.std).Key("rms").Value(s.rms).Key("max_abs").Value(s.max_abs);
  } else {
    j.Key("mean").Null().Key("std").Null().Key("rms").Null().Key("max_abs").Null();
  }
  j.EndObject();
}

void WriteAngleStats(JsonWriter& j, const AngleErrorStats& a, bool azimuth) {
  j.BeginObject();
  j.Key("inc");
  WriteStats(j, a.inc);
  j.Key("tf");
  WriteStats(j, a.tf);
  if (azimuth) {
    j.Key("azi");
    WriteStats(j, a.azi);
  }
  j.EndObject();
}

void WriteQc(JsonWriter& j, const FieldQc& q, bool magnetic) {
  j.BeginObject();
  j.Key("gravity_total");
  WriteStats(j, q.gravity_total);
  if (magnetic) {
    j.Key("field_total");
    WriteStats(j, q.field_total);
    j.Key("dip");
    WriteStats(j, q.dip);
  }
  j.EndObject();
}

void WriteStaticDetection(JsonWriter& j, const StaticDetection& d) {
  j.Key("static").BeginObject();
  j.Key("source").Value(d.source).Key("triad").Value(ToString(d.triad)).Key("rows").Value(d.rows);
  j.Key("sample_s").Value(d.sample_s).Key("window_samples").Value(d.window);
  j.Key("noise_floor").Value(d.noise_floor).Key("threshold").Value(d.threshold);
  j.Key("automatic").Value(d.automatic).Key("seconds").Value(d.seconds);
  j.Key("candidates").BeginArray();
  for (const auto& c : d.candidates) {
    j.BeginObject().Key("multiplier").Value(c.multiplier).Key("threshold").Value(c.threshold);
    j.Key("intervals").Value(c.intervals).Key("cost_per_residual");
    if (c.cost_per_residual >= 0) j.Value(c.cost_per_residual);
    else j.Null();
    if (!c.note.empty()) j.Key("note").Value(c.note);
    j.EndObject();
  }
  j.EndArray();
  j.Key("intervals").BeginArray();
  for (size_t k = 0; k < d.intervals.size(); ++k) {
    const StaticInterval& iv = d.intervals[k];
    j.BeginObject().Key("interval").Value("I" + std::to_string(k + 1)).Key("start_s").Value(iv.t_start);
    j.Key("end_s").Value(iv.t_end).Key("samples").Value(iv.samples()).Key("first_line").Value(iv.first_line);
    j.Key("last_line").Value(iv.last_line).EndObject();
  }
  j.EndArray();
  j.EndObject();
}

}  // namespace

namespace {

// A row of stations.csv goes into a buffer appended once: an append per
// number cost more than the number. At most 24 numbers of 25 characters
// each. Each writer puts its field at c and returns the end (a plain
// pointer, which the compiler keeps in a register).
constexpr size_t kRowBuffer = 1024;

inline char* Put(char* c, const char* text, size_t n) {
  std::memcpy(c, text, n);
  return c + n;
}
// Each number as printf's %.9g (%.10g for vectors and totals, %.4g for
// normalised residuals) would write it; empty when undefined.
inline char* Num(char* c, double v, int precision = 9) {
  *c++ = ',';
  return FormatGeneral(c, v, precision);
}
inline char* Opt(char* c, const std::optional<double>& v) {
  if (v) return Num(c, *v);
  *c = ',';
  return c + 1;
}
inline char* Commas(char* c, int n) {
  for (int i = 0; i < n; ++i) *c++ = ',';
  return c;
}

// A magnetometer alone: its total, and the empty columns of the angles.
inline char* MagnetometerOnlyFields(char* c, const StationResults& r, const FitResult* fit, bool ref, size_t s) {
  c = Commas(c, ref ? 7 : 4);
  c = Num(c, r.b[s].norm(), 10);
  c = Commas(c, ref ? 2 : 1);
  if (fit && ref) {
    c = Commas(c, 4);
    const std::vector<float>& nb = fit->evaluation.normalised_b;
    c = nb.empty() ? Commas(c, 1) : Num(c, nb[s], 4);
  }
  return c;
}

// The computed angles, their errors, totals, and the "before" and residuals.
inline char* AngleFields(char* c, const StationResults& r, const FitResult* fit, bool ref, bool mag, size_t s) {
  const ComputedAngles a = r.Angles(s);
  c = Opt(Opt(Num(c, a.inc_deg), a.tf_deg), a.azi_deg);
  if (ref) c = Opt(Opt(Num(c, r.errors[s].d_inc), r.errors[s].d_tf), r.errors[s].d_azi);
  c = Num(c, a.g_total, 10);
  c = mag ? Num(c, a.b_total, 10) : Commas(c, 1);
  c = Opt(c, a.dip_deg);
  if (ref) c = Put(c, r.errors[s].excluded ? ",1" : ",0", 2);
  if (fit && ref) {
    const StationErrors& e = fit->evaluation.before_errors[s];
    c = Opt(Opt(Num(c, e.d_inc), e.d_tf), e.d_azi);
    for (const std::vector<float>* v : {&fit->evaluation.normalised_g, &fit->evaluation.normalised_b})
      c = v->empty() ? Commas(c, 1) : Num(c, (*v)[s], 4);
  }
  return c;
}

// The rows [first, last) of stations.csv, appended to *out.
void StationRows(const Dataset& d, const StationResults& r, const FitResult* fit, size_t first, size_t last,
                 std::string* out) {
  const bool ref = d.has_angles;
  const bool grav = r.gravity;
  const bool mag = d.has_magnetic;
  char row[kRowBuffer];
  for (size_t s = first; s < last; ++s) {
    *out += CsvText(d.station[s]);
    char* c = row;
    if (fit) c = fit->prepared.is_holdout[s] ? Put(c, ",holdout", 8) : Put(c, ",fit", 4);
    if (ref) c = Num(Num(Num(c, d.angles[s].inc_deg), d.angles[s].tf_deg), d.angles[s].azi_deg);
    for (int i = 0; i < 3; ++i) c = grav ? Num(c, r.g[s][i], 10) : Commas(c, 1);
    for (int i = 0; i < 3; ++i) c = mag ? Num(c, r.b[s][i], 10) : Commas(c, 1);
    c = grav ? AngleFields(c, r, fit, ref, mag, s) : MagnetometerOnlyFields(c, r, fit, ref, s);
    *c++ = '\n';
    out->append(row, static_cast<size_t>(c - row));
  }
}

}  // namespace

std::vector<std::string> StationsCsvColumns(const Dataset& d, bool fit) {
  const bool ref = d.has_angles;
  std::vector<std::string> c = {"station"};
  auto add = [&c](std::initializer_list<const char*> names) { c.insert(c.end(), names.begin(), names.end()); };
  if (fit) add({"split"});
  if (ref) add({"inc_ref", "tf_ref", "azi_ref"});
  add({"Gx", "Gy", "Gz", "Bx", "By", "Bz", "inc", "tf", "azi"});
  if (ref) add({"d_inc", "d_tf", "d_azi"});
  add({"g_total", "b_total", "dip"});
  if (ref) add({"tf_azi_excluded"});
  if (fit && ref) add({"d_inc_before", "d_tf_before", "d_azi_before", "res_g", "res_b"});
  return c;
}

void WriteStationsCsv(const Dataset& d, const StationResults& r, const FitResult* fit,
                      const std::function<void(const std::string&)>& sink, size_t block_rows, int threads) {
  std::string header;
  for (const std::string& name : StationsCsvColumns(d, fit != nullptr)) header += (header.empty() ? "" : ",") + name;
  header += "\n";
  const size_t n = d.size();
  const size_t row_bytes = fit ? 300 : 230;
  block_rows = std::max<size_t>(block_rows, 1);
  const size_t blocks = n == 0 ? 0 : (n - 1) / block_rows + 1;
  // Formatted on `threads` threads (or this one) while this one hands the
  // blocks to the sink in order; the text is the same for any number.
  sink(header);
  OrderedBlocks(
      threads, blocks, 2,
      [&](size_t i, std::string* text) {
        const size_t first = i * block_rows, rows = std::min(block_rows, n - first);
        text->reserve(rows * row_bytes);
        StationRows(d, r, fit, first, first + rows, text);
      },
      sink);
}

std::string StationsCsv(const Dataset& d, const StationResults& r, const FitResult* fit) {
  std::string all;
  WriteStationsCsv(d, r, fit, [&all](const std::string& piece) { all += piece; }, static_cast<size_t>(-1));
  return all;
}

CoefficientsFile ToCoefficientsFile(const FitResult& r) {
  CoefficientsFile c;
  c.model_plugin = r.model->name();
  c.model_options = r.model->options();
  c.temperature = r.config.temperature;
  for (size_t i = 0; i < r.prepared.constant_names.size(); ++i)
    c.constants.emplace_back(r.prepared.constant_names[i], r.prepared.constants[i]);
  c.reference = r.evaluation.reference;  // with objective.estimate's fitted values
  c.axes = r.config.dataset.axes;
  c.columns = r.config.dataset.columns;
  c.min_inclination_deg = r.config.min_inclination_deg;
  c.status = ToString(r.status);
  c.incal_version = INCAL_VERSION;
  c.tool = r.config.tool;
  for (const auto& k : r.coefficients)
    if (!k.unused && k.group != CoefficientGroup::kReference) c.parameters.push_back({k.name, k.value, k.sigma, ToString(k.kind), k.unit});
  if (!r.prepared.unused.empty())
    for (int t : {INCAL_TRIAD_GRAVITY, INCAL_TRIAD_MAGNETIC, INCAL_TRIAD_RATE})
      if (r.prepared.triads & INCAL_TRIAD_BIT(t)) c.triads.push_back(AbiTriadName(t));
  return c;
}

namespace {

// report.json's sections, in the document's order.

// What was fitted: the tool, the units, the model and solver, the reference.
void WriteReportHeader(JsonWriter& j, const FitResult& r, bool mag) {
  j.Key("status").Value(ToString(r.status)).Key("message").Value(r.status_message);
  j.Key("incal_version").Value(INCAL_VERSION);
  const ToolMetadata& tool = r.config.tool;
  j.Key("tool").BeginObject().Key("serial").Value(tool.serial).Key("type").Value(tool.type);
  j.Key("operator").Value(tool.operator_name).Key("stand").Value(tool.stand).Key("date").Value(tool.date).EndObject();
  j.Key("units").BeginObject();
  if (r.config.reference.has_gravity) j.Key("gravity").Value(GravityUnit(r.config.reference));
  if (mag) j.Key("magnetic").Value(kMagneticUnit);
  j.Key("angles").Value("deg").Key("time").Value("ms").EndObject();
  j.Key("model").Value(r.model->name()).Key("solver").Value(r.prepared.solver);
  j.Key("temperature_order").Value(r.config.temperature.order);
  j.Key("strategy").Value(ToString(r.config.strategy)).Key("objective").Value(ToString(r.config.objective.kind));
  j.Key("dataset").Value(r.data->path);
  // The reference the results are judged against: as configured, or as
  // estimated (objective.estimate; the estimates are also coefficients).
  const ReferenceField& ref = r.evaluation.reference;
  j.Key("reference").BeginObject().Key("gravity").Value(ref.gravity).Key("field_nT").Value(ref.field_nT);
  j.Key("dip_deg").Value(ref.dip_deg).Key("declination_deg").Value(ref.declination_deg);
  j.Key("estimated").BeginArray();
  const ReferenceEstimate& e = r.config.objective.estimate;
  if (e.gravity) j.Value("gravity");
  if (e.field) j.Value("field");
  if (e.dip) j.Value("dip");
  j.EndArray().EndObject();
}

// The solve: stations and parameters, start, costs, residuals, noise, loss.
void WriteReportSolve(JsonWriter& j, const FitResult& r, bool mag) {
  const FitPreparation& p = r.prepared;
  j.Key("stations").BeginObject().Key("fit").Value(p.fit_stations).Key("holdout").Value(p.holdout_stations).EndObject();
  j.Key("parameters").Value(r.coefficients.size());
  j.Key("free_parameters").Value(r.assessment.free_names.size());
  j.Key("start").Value(r.solve.start);
  j.Key("iterations").Value(r.solve.iterations);
  j.Key("cost").BeginObject().Key("initial").Value(r.solve.cost_initial).Key("final").Value(r.solve.cost_final);
  j.EndObject();
  j.Key("cost_history").BeginArray();
  for (const auto& h : r.solve.cost_history) j.BeginArray().Value(h.iteration).Value(h.cost).EndArray();
  j.EndArray();
  j.Key("residual_rms").BeginObject();  // invariant objective: of the magnitudes
  if (p.triads & INCAL_TRIAD_BIT(INCAL_TRIAD_GRAVITY)) j.Key("gravity").Value(r.evaluation.residual_rms_gravity);
  if (mag) j.Key("magnetic").Value(r.evaluation.residual_rms_magnetic);
  j.EndObject();
  const Uncertainty& u = r.assessment.uncertainty;
  j.Key("noise_estimate").BeginObject();
  for (size_t k = 0; k < u.group_sigma.size(); ++k)
    j.Key(p.residual_groups[k].name).Value(u.group_sigma[k] * p.residual_groups[k].sigma);
  j.EndObject();
  const LossSpec& loss = r.config.objective.loss;
  j.Key("loss").BeginObject().Key("kind").Value(ToString(loss.kind));
  if (loss.kind != LossKind::kNone) {
    j.Key("scale").Value(loss.scale);
    j.Key("noise_mad").BeginObject();
    for (size_t k = 0; k < r.robust.noise.size(); ++k) j.Key(p.residual_groups[k].name).Value(r.robust.noise[k]);
    j.EndObject();
    j.Key("plain_fit").BeginObject().Key("iterations").Value(r.robust.plain_iterations);
    j.Key("cost").Value(r.robust.plain_cost).EndObject();
  }
  j.EndObject();
}

// The evaluation: the stations farthest off, angles before and after, QC.
void WriteReportEvaluation(JsonWriter& j, const FitResult& r, bool mag) {
  const FitEvaluation& e = r.evaluation;
  for (const auto* list : {&e.largest_residuals, &e.down_weighted}) {
    j.Key(list == &e.down_weighted ? "down_weighted" : "largest_residuals").BeginArray();
    for (const auto& f : *list) {
      j.BeginObject().Key("station").Value(f.station).Key("group").Value(ToString(f.triad));
      j.Key("normalised").Value(f.normalised).Key("split").Value(f.holdout ? "holdout" : "fit").EndObject();
    }
    j.EndArray();
  }
  j.Key("max_normalised_residual").Value(r.config.max_normalised_residual);
  j.Key("angles").BeginObject();
  j.Key("before").BeginObject().Key("fit");
  WriteAngleStats(j, e.before_fit, mag);
  j.Key("holdout");
  WriteAngleStats(j, e.before_holdout, mag);
  j.EndObject();
  j.Key("after").BeginObject().Key("fit");
  WriteAngleStats(j, e.after_fit, mag);
  j.Key("holdout");
  WriteAngleStats(j, e.after_holdout, mag);
  j.EndObject();
  j.EndObject();
  j.Key("min_inclination_deg").Value(r.config.min_inclination_deg);
  j.Key("qc");
  WriteQc(j, e.qc_after, mag);
  j.Key("qc_before");
  WriteQc(j, e.qc_before, mag);
}

// The assessment: what was held, the limits, rank and weak coefficients,
// the triads fitted.
void WriteReportAssessment(JsonWriter& j, const FitResult& r) {
  const FitAssessment& a = r.assessment;
  j.Key("fixed_weak").BeginArray();
  for (const auto& n : a.fixed_weak) j.Value(n);
  j.EndArray();
  const WeakLimits& limits = r.config.weak_limits;
  j.Key("weak_limits").BeginObject().Key("scale").Value(limits.scale);
  j.Key("bias").Value(limits.bias).Key("nonlinear").Value(limits.nonlinear);
  j.Key("angle_deg").Value(limits.angle_deg).EndObject();
  j.Key("identifiability").BeginObject();
  j.Key("rank").Value(a.identifiability.rank).Key("condition").Value(a.identifiability.condition);
  j.Key("weak").BeginArray();  // by rank, then by physical sigma
  for (const auto& c : r.coefficients)
    if (c.weak) j.Value(c.name);
  j.EndArray();
  j.Key("weak_by_sigma").BeginArray();
  for (const auto& w : a.weak_by_sigma) j.Value(r.coefficients[w.index].name + ": " + w.reason);
  j.EndArray();
  j.Key("directions").BeginArray();
  for (const auto& d : a.identifiability.directions) j.Value(d);
  j.EndArray();
  j.Key("gauge").BeginArray();  // invariant objective: what no invariant sees, and the coefficient held
  for (const auto& g : r.prepared.gauge) j.Value(g);
  j.EndArray();
  j.EndObject();
  j.Key("triads").BeginArray();
  for (int t : {INCAL_TRIAD_GRAVITY, INCAL_TRIAD_MAGNETIC, INCAL_TRIAD_RATE})
    if (r.prepared.triads & INCAL_TRIAD_BIT(t)) j.Value(AbiTriadName(t));
  j.EndArray();
  j.Key("unused").BeginArray();  // coefficients of a triad the data lack
  for (const auto& n : r.prepared.unused) j.Value(n);
  j.EndArray();
}

// The coefficients with their sigmas, the strongest correlations.
void WriteReportCoefficients(JsonWriter& j, const FitResult& r) {
  j.Key("coefficients").BeginArray();
  for (const auto& c : r.coefficients) {
    if (c.unused) continue;
    j.BeginObject().Key("name").Value(c.name).Key("group").Value(ToString(c.group)).Key("kind").Value(ToString(c.kind));
    j.Key("unit").Value(c.unit).Key("value").Value(c.value).Key("sigma").Value(c.sigma);
    j.Key("value_over_sigma").Value(c.ValueOverSigma()).Key("fixed").Value(c.fixed).Key("weak").Value(c.weak);
    if (c.weak) j.Key("weak_reason").Value(c.weak_reason);
    if (c.gauge) j.Key("gauge").Value(true);
    j.EndObject();
  }
  j.EndArray();
  j.Key("correlations").BeginArray();
  const std::vector<std::string>& names = r.assessment.free_names;
  for (const auto& c : r.assessment.uncertainty.strongest)
    j.BeginObject().Key("a").Value(names[c.a]).Key("b").Value(names[c.b]).Key("value").Value(c.value).EndObject();
  j.EndArray();
}

void WriteReportJson(JsonWriter& j, const FitResult& r) {
  const bool mag = r.model->UsesTriad(INCAL_TRIAD_MAGNETIC);
  j.BeginObject();
  WriteReportHeader(j, r, mag);
  WriteReportSolve(j, r, mag);
  WriteReportEvaluation(j, r, mag);
  WriteReportAssessment(j, r);
  if (r.static_detection) WriteStaticDetection(j, *r.static_detection);
  if (r.rate_series) WriteRateSeriesJson(j, *r.rate_series);
  WriteReportCoefficients(j, r);
  j.Key("time_ms").BeginObject().Key("fit").Value(r.time_fit_ms).Key("total").Value(r.time_total_ms).EndObject();
  j.EndObject();
}
}  // namespace

std::string ReportJson(const FitResult& r) {
  JsonWriter j;
  WriteReportJson(j, r);
  return j.str();
}

void ReportJson(const FitResult& r, JsonSink* sink) {
  JsonWriter j(sink);
  WriteReportJson(j, r);
}

std::vector<std::string> FitOutputNames() {
  return {"coefficients.yaml", "report.json",      "stations.csv",     "report.html",
          "intervals.csv",     "motions.csv",      "certificate.json", "certificate.html", "certificate.pdf"};
}

std::string WriteFitOutputs(const FitResult& r, const std::string& dir, Durability durability, int threads,
                            std::vector<OutputFile> extra) {
  namespace fs = std::filesystem;
  // With threads to spare report.html is made while stations.csv is
  // written (the future's destructor waits for it on any way out).
  std::future<std::string> html =
      std::async(threads > 1 ? std::launch::async : std::launch::deferred, [&r] { return FitReportHtml(r); });
  std::vector<OutputFile> files = {
      {"coefficients.yaml", ToCoefficientsFile(r).ToYaml()},
      {"report.json", ReportJson(r)},
      {"stations.csv", OutputFile::Producer([&r, threads](const std::function<void(const std::string&)>& write) {
         WriteStationsCsv(*r.data, r.evaluation.after, &r, write, threads > 1 ? 1024 : 4096, threads);
       })},
      {"report.html",
       OutputFile::Producer([&html](const std::function<void(const std::string&)>& write) { write(html.get()); })}};
  if (r.static_detection) files.push_back({"intervals.csv", IntervalsCsv(*r.static_detection)});
  if (r.rate_series) files.push_back({"motions.csv", RateMotionsCsv(*r.rate_series)});
  for (OutputFile& f : extra) files.push_back(std::move(f));
  return WriteOutputSet(dir, std::move(files), FitOutputNames(), durability);
}

}  // namespace incal
