#include "jobs/apply.h"

#include <cmath>
#include <filesystem>

#include "base/errors.h"
#include "base/number_text.h"
#include "base/ordered_blocks.h"
#include "io/input_file.h"
#include "io/output_set.h"
#include "outputs/fit_outputs.h"

namespace incal {

namespace {

// What both forms of apply share: the checked coefficients, the model with
// its constants, and the layout to read the data with.
struct Prepared {
  CoefficientsFile coefficients;
  std::unique_ptr<Model> model;
  std::vector<double> params;
  std::vector<std::string> names;  // of params
  DatasetSpec spec;
  DatasetRequirements need;
  std::vector<std::string> warnings;
};

// The file as incal wrote it, from a converged fit (or --force, with a
// warning for each).
CoefficientsFile ReadTrustedCoefficients(const std::string& coefficients_path, bool force,
                                         std::vector<std::string>* warnings) {
  // Beside an output set's manifest the file must be the one the fit wrote.
  const std::filesystem::path file(coefficients_path);
  const std::string dir = file.has_parent_path() ? file.parent_path().string() : ".";
  std::string why;
  if (std::filesystem::exists(std::filesystem::path(dir) / kManifestName) &&
      !VerifyOutputSet(dir, &why, file.filename().string()))
    throw ConfigError(coefficients_path + ": not part of a complete output set: " + why);
  CoefficientsFile c = CoefficientsFile::Read(coefficients_path);
  // Without the manifest (a file copied out of its set), the file's own
  // checksum still shows an edit.
  if (c.EditedAfterWriting()) {
    const std::string what = coefficients_path + ": values_sha256: " +
                             (c.values_sha256.empty() ? std::string("missing") : "does not match the values") +
                             ": the file was changed after incal wrote it";
    if (!force) throw ConfigError(what + "; pass --force to apply it anyway");
    warnings->push_back(what + "; applying it anyway (--force)");
  }
  if (c.status != ToString(FitStatus::kConverged)) {
    const std::string what = coefficients_path + ": status: the fit that wrote these coefficients is '" +
                             (c.status.empty() ? std::string("unknown") : c.status) + "', not 'converged'";
    if (!force)
      throw ConfigError(what + "; its coefficients may be wrong (see its report.json). Pass --force to apply "
                               "them anyway");
    warnings->push_back(what + "; applying them anyway (--force)");
  }
  return c;
}

// Every coefficient the fitted triads use, in the model's order, from the
// file's parameters (which must be exactly those).
std::vector<double> ParametersInModelOrder(const CoefficientsFile& c, const Model& model,
                                           const std::vector<std::string>& names,
                                           const std::string& coefficients_path) {
  const std::vector<bool> used = UsedCoefficients(model);
  std::vector<double> p(names.size(), 0.0);
  size_t k = 0;
  for (size_t i = 0; i < names.size(); ++i) {
    if (!used[i % model.num_parameters()]) continue;
    if (k >= c.parameters.size())
      throw DataError(coefficients_path + ": parameters: " + std::to_string(c.parameters.size()) +
                      " entries; model '" + model.name() + "' has more (next: '" + names[i] + "')");
    if (c.parameters[k].name != names[i])
      throw DataError(coefficients_path + ": parameters[" + std::to_string(k) + "]: expected '" + names[i] +
                      "' (the model's order); got '" + c.parameters[k].name + "'");
    p[i] = c.parameters[k++].value;
  }
  if (k != c.parameters.size())
    throw DataError(coefficients_path + ": parameters: " + std::to_string(c.parameters.size()) + " entries; model '" +
                    model.name() + "' has " + std::to_string(k));
  return p;
}

void SetModelConstants(const CoefficientsFile& c, const std::string& coefficients_path, Model* model) {
  const auto& cnames = model->constant_names();
  std::vector<double> constants(cnames.size());
  for (size_t i = 0; i < cnames.size(); ++i) {
    bool found = false;
    for (const auto& kv : c.constants)
      if (kv.first == cnames[i]) constants[i] = kv.second, found = true;
    if (!found) throw DataError(coefficients_path + ": constants." + cnames[i] + ": missing; the model needs it");
  }
  model->SetConstants(constants);
}

Prepared Prepare(const std::string& coefficients_path, const std::string& data_path, const PluginRegistry& plugins,
                 bool force) {
  AppliedModel m = LoadAppliedModel(coefficients_path, plugins, force);
  Prepared out;
  out.coefficients = std::move(m.coefficients);
  out.model = std::move(m.model);
  out.params = std::move(m.params);
  out.names = std::move(m.names);
  out.warnings = std::move(m.warnings);
  const CoefficientsFile& c = out.coefficients;
  out.spec.path = data_path;
  out.spec.columns = c.columns;
  out.spec.axes = c.axes;
  out.need.gravity = out.model->UsesTriad(INCAL_TRIAD_GRAVITY);
  out.need.magnetic = out.model->UsesTriad(INCAL_TRIAD_MAGNETIC);
  out.need.temp = c.temperature.order > 0;
  return out;
}

void CheckSerial(const Prepared& p, const Dataset& data, const std::string& coefficients_path,
                 std::vector<std::string>* warnings) {
  const std::string& want = p.coefficients.tool.serial;
  auto serial = data.metadata.find("serial");
  if (serial != data.metadata.end() && !want.empty() && serial->second != want)
    warnings->push_back(p.spec.path + ": the data declares serial '" + serial->second + "' but " + coefficients_path +
                        " was fitted for tool serial '" + want + "'");
}

StationResults EvaluateWith(const Prepared& p, const std::vector<double>& params, const Dataset& data) {
  const CoefficientsFile& c = p.coefficients;
  std::unique_ptr<TemperatureTerms> temperature;
  if (c.temperature.order > 0)
    temperature = std::make_unique<TemperatureTerms>(c.temperature, data.temp, p.model->num_parameters());
  return EvaluateStations(*p.model, params, data, c.reference, c.min_inclination_deg, temperature.get());
}

bool Finite(const Eigen::Vector3d& v) { return std::isfinite(v.squaredNorm()); }

// Station s of d alone.
Dataset OneStation(const Dataset& d, size_t s) {
  Dataset one = d;
  one.station = {d.station[s]};
  one.line = {d.line[s]};
  if (d.has_gravity) one.raw_g.assign(d.raw_g.begin() + 3 * s, d.raw_g.begin() + 3 * s + 3);
  if (d.has_magnetic) one.raw_b.assign(d.raw_b.begin() + 3 * s, d.raw_b.begin() + 3 * s + 3);
  if (d.has_angles) one.angles = {d.angles[s]};
  if (d.has_temp) one.temp = {d.temp[s]};
  if (d.has_time) one.time = {d.time[s]};
  return one;
}

// A coefficient far out of range (1e300 passes the file's range check) makes
// corrected vectors or their totals infinite, and the angles nonsense: the
// first such station is refused, naming the coefficients that do it (those
// that, reset to nominal, make that station finite).
void CheckFinite(const Prepared& p, const Dataset& data, const StationResults& r, const std::string& coefficients_path) {
  const bool mag = p.model->UsesTriad(INCAL_TRIAD_MAGNETIC) && data.has_magnetic;
  size_t s = 0;
  while (s < data.size() && (!r.gravity || Finite(r.g[s])) && (!mag || Finite(r.b[s]))) ++s;
  if (s == data.size()) return;
  const Dataset one = OneStation(data, s);
  const std::vector<double> nominal = p.model->Nominal(1.0, 1.0);
  std::string culprits;
  for (size_t i = 0; i < p.params.size(); ++i) {
    const double reset = i < nominal.size() ? nominal[i] : 0.0;
    if (p.params[i] == reset) continue;
    std::vector<double> q = p.params;
    q[i] = reset;
    const StationResults t = EvaluateWith(p, q, one);
    if ((!t.gravity || Finite(t.g[0])) && (!mag || Finite(t.b[0])))
      culprits += (culprits.empty() ? "" : ", ") + p.names[i] + " = " + FormatG(p.params[i], 6);
  }
  throw DataError(coefficients_path + ": parameters: " +
                  (culprits.empty() ? std::string("the coefficients together make")
                                    : culprits + (culprits.find(',') == std::string::npos ? " makes" : " make")) +
                  " the corrected field of " + data.Where(s) + " (station " + data.station[s] +
                  ") infinite or not a number; a calibration coefficient of that size is no calibration");
}

StationResults Evaluate(const Prepared& p, const Dataset& data, const std::string& coefficients_path) {
  StationResults r = EvaluateWith(p, p.params, data);
  CheckFinite(p, data, r, coefficients_path);
  return r;
}

}  // namespace

AppliedModel LoadAppliedModel(const std::string& coefficients_path, const PluginRegistry& plugins, bool force) {
  AppliedModel out;
  out.coefficients = ReadTrustedCoefficients(coefficients_path, force, &out.warnings);
  const CoefficientsFile& c = out.coefficients;
  out.model = std::make_unique<Model>(plugins.Find(INCAL_PLUGIN_MODEL, c.model_plugin, coefficients_path + ": model.plugin"),
                                      c.model_options, coefficients_path + ": model.options");
  Model& model = *out.model;
  if (!c.triads.empty()) {
    uint32_t present = 0;
    for (const auto& t : c.triads)
      present |= INCAL_TRIAD_BIT(t == "gravity" ? INCAL_TRIAD_GRAVITY : t == "magnetic" ? INCAL_TRIAD_MAGNETIC : INCAL_TRIAD_RATE);
    if ((model.triads() & present) != present)
      throw DataError(coefficients_path + ": model.triads: model '" + model.name() + "' does not correct every triad listed");
    model.RestrictTriads(present);
  }
  out.names = TemperatureTerms::Names(model.parameter_names(), c.temperature.order);
  out.params = ParametersInModelOrder(c, model, out.names, coefficients_path);
  SetModelConstants(c, coefficients_path, &model);
  return out;
}

ApplyResult Apply(const std::string& coefficients_path, const std::string& data_path, const PluginRegistry& plugins,
                  bool force) {
  Prepared p = Prepare(coefficients_path, data_path, plugins, force);
  ApplyResult out;
  out.warnings = std::move(p.warnings);
  out.data = std::make_shared<Dataset>(ReadDataset(p.spec, p.need));
  out.stations = Evaluate(p, *out.data, coefficients_path);
  CheckSerial(p, *out.data, coefficients_path, &out.warnings);
  out.coefficients = std::move(p.coefficients);
  return out;
}

ApplySummary ApplyStreaming(const std::string& coefficients_path, const std::string& data_path,
                            const PluginRegistry& plugins, bool force,
                            const std::function<void(const std::string&)>& sink, size_t block_rows, int threads) {
  Prepared p = Prepare(coefficients_path, data_path, plugins, force);
  ApplySummary out;
  out.warnings = std::move(p.warnings);
  InputLines in(p.spec.path, p.spec.max_bytes, "the dataset file");
  DatasetReader reader(in, p.spec, p.need);
  CheckSerial(p, reader.Header(), coefficients_path, &out.warnings);
  out.has_angles = reader.Header().has_angles;
  out.has_magnetic = reader.Header().has_magnetic;
  // Blocks read in order, corrected and formatted on `threads` workers,
  // handed to the sink in order on this thread.
  struct Block {
    Dataset data;
    size_t first_row = 0;
    std::string text;
    std::vector<StationErrors> errors;
  };
  size_t read_rows = 0;
  AngleErrorAccumulator errors;
  OrderedPipeline<Block>(
      threads, 2,
      [&](Block* b) {
        b->data = reader.Header();
        const size_t n = reader.ReadRows(&b->data, block_rows);
        if (n == 0 && read_rows == 0) throw DataError(p.spec.path + ": no data rows after the header");
        b->first_row = read_rows;
        read_rows += n;
        return n > 0;
      },
      [&](Block* b) {
        const StationResults r = Evaluate(p, b->data, coefficients_path);
        b->text.clear();
        WriteStationsCsv(b->data, r, nullptr, [b](const std::string& t) { b->text += t; }, b->data.size() + 1);
        if (b->first_row > 0) b->text.erase(0, b->text.find('\n') + 1);  // the header once
        b->errors = r.errors;
      },
      [&](Block* b) {
        sink(b->text);
        out.rows += b->data.size();
        for (const auto& e : b->errors) errors.Add(e);
      });
  out.errors = errors.Result(out.has_magnetic);
  return out;
}

}  // namespace incal
