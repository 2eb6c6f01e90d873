#include "incal/apply.h"

#include <filesystem>

#include "incal/errors.h"
#include "incal/output_set.h"

namespace incal {

ApplyResult Apply(const std::string& coefficients_path, const std::string& data_path, const PluginRegistry& plugins,
                  bool force) {
  ApplyResult out;
  // Beside an output set's manifest the file must be the one the fit wrote.
  const std::filesystem::path file(coefficients_path);
  const std::string dir = file.has_parent_path() ? file.parent_path().string() : ".";
  std::string why;
  if (std::filesystem::exists(std::filesystem::path(dir) / kManifestName) &&
      !VerifyOutputSet(dir, &why, file.filename().string()))
    throw ConfigError(coefficients_path + ": not part of a complete output set: " + why);
  out.coefficients = CoefficientsFile::Read(coefficients_path);
  const CoefficientsFile& c = out.coefficients;
  if (c.status != ToString(FitStatus::kConverged)) {
    const std::string what = coefficients_path + ": status: the fit that wrote these coefficients is '" +
                             (c.status.empty() ? std::string("unknown") : c.status) + "', not 'converged'";
    if (!force)
      throw ConfigError(what + "; its coefficients may be wrong (see its report.json). Pass --force to apply "
                               "them anyway");
    out.warnings.push_back(what + "; applying them anyway (--force)");
  }
  Model model(plugins.Find(INCAL_PLUGIN_MODEL, c.model_plugin, coefficients_path + ": model.plugin"), c.model_options,
              coefficients_path + ": model.options");

  const std::vector<std::string> names = TemperatureTerms::Names(model.parameter_names(), c.temperature.order);
  if (c.parameters.size() != names.size())
    throw DataError(coefficients_path + ": parameters: " + std::to_string(c.parameters.size()) +
                    " entries; model '" + model.name() + "' has " + std::to_string(names.size()));
  std::vector<double> p(names.size());
  for (size_t i = 0; i < names.size(); ++i) {
    if (c.parameters[i].name != names[i])
      throw DataError(coefficients_path + ": parameters[" + std::to_string(i) + "]: expected '" + names[i] +
                      "' (the model's order); got '" + c.parameters[i].name + "'");
    p[i] = c.parameters[i].value;
  }
  const auto& cnames = model.constant_names();
  std::vector<double> constants(cnames.size());
  for (size_t i = 0; i < cnames.size(); ++i) {
    bool found = false;
    for (const auto& kv : c.constants)
      if (kv.first == cnames[i]) constants[i] = kv.second, found = true;
    if (!found) throw DataError(coefficients_path + ": constants." + cnames[i] + ": missing; the model needs it");
  }
  model.SetConstants(constants);

  DatasetSpec spec;
  spec.path = data_path;
  spec.columns = c.columns;
  spec.axes = c.axes;
  DatasetRequirements need;
  need.gravity = model.UsesTriad(INCAL_TRIAD_GRAVITY);
  need.magnetic = model.UsesTriad(INCAL_TRIAD_MAGNETIC);
  need.temp = c.temperature.order > 0;
  out.data = std::make_shared<Dataset>(ReadDataset(spec, need));
  std::unique_ptr<TemperatureTerms> temperature;
  if (c.temperature.order > 0)
    temperature = std::make_unique<TemperatureTerms>(c.temperature, out.data->temp, model.num_parameters());
  out.stations = EvaluateStations(model, p, *out.data, c.reference, c.min_inclination_deg, temperature.get());
  auto serial = out.data->metadata.find("serial");
  if (serial != out.data->metadata.end() && !c.tool.serial.empty() && serial->second != c.tool.serial)
    out.warnings.push_back(data_path + ": the data declares serial '" + serial->second + "' but " + coefficients_path +
                           " was fitted for tool serial '" + c.tool.serial + "'");
  return out;
}

}  // namespace incal
