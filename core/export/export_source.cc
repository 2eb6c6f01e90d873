#include "export/export_source.h"

#include <filesystem>

#include <yaml-cpp/yaml.h>

#include "base/errors.h"
#include "base/sha256.h"
#include "incal/version.h"
#include "io/input_file.h"
#include "jobs/apply.h"

namespace incal {

namespace {

// The data the fit read, as its report.json beside the coefficients names it.
std::string FitDataPath(const std::string& coefficients_path) {
  const std::filesystem::path report = std::filesystem::path(coefficients_path).parent_path() / "report.json";
  if (!std::filesystem::exists(report)) return "";
  try {
    const YAML::Node r = YAML::LoadFile(report.string());
    if (r["dataset"] && r["dataset"].IsScalar()) return r["dataset"].as<std::string>();
  } catch (const YAML::Exception&) {
  }
  return "";
}

Eigen::Matrix3d AxisMatrix(const AxisMap& axes) {
  Eigen::Matrix3d m;
  for (int j = 0; j < 3; ++j) {
    double raw[3] = {0, 0, 0}, tool[3];
    raw[j] = 1;
    axes.Apply(raw, tool);
    for (int i = 0; i < 3; ++i) m(i, j) = tool[i];
  }
  return m;
}

std::string ModelDescription(const CoefficientsFile& c) {
  std::string s = c.model_plugin;
  std::string opts;
  for (const auto& o : c.model_options) opts += (opts.empty() ? "" : ", ") + o.first + ": " + o.second;
  if (!opts.empty()) s += " (" + opts + ")";
  if (c.temperature.order > 0) s += ", temperature order " + std::to_string(c.temperature.order);
  return s;
}

void CheckVersion(const CoefficientsFile& c, const std::string& path, bool force, std::vector<std::string>* warnings) {
  if (c.incal_version == INCAL_VERSION) return;
  const std::string what = path + ": incal_version: written by incal " +
                           (c.incal_version.empty() ? std::string("of unknown version") : c.incal_version) +
                           ", this is incal " + INCAL_VERSION +
                           "; its model plugin may have changed meaning since";
  if (!force) throw ConfigError(what + ". Refit with this incal, or pass --force to export it anyway");
  warnings->push_back(what + "; exporting it anyway (--force)");
}

void ReadStations(const std::string& coefficients_path, const PluginRegistry& plugins, bool force, ExportSource* s) {
  const ApplyResult r = Apply(coefficients_path, s->data_path, plugins, force);
  const Dataset& d = *r.data;
  const Eigen::Matrix3d to_raw = s->axes.transpose();  // a signed permutation's inverse
  for (size_t i = 0; i < d.size(); ++i) {
    ExportStation st;
    st.name = d.station[i];
    for (int t = 0; t < 2; ++t) {
      const bool has = t == 0 ? d.has_gravity : d.has_magnetic;
      if (!has) continue;
      const std::vector<double>& raw = t == 0 ? d.raw_g : d.raw_b;
      const Eigen::Vector3d v = to_raw * Eigen::Vector3d(raw[3 * i], raw[3 * i + 1], raw[3 * i + 2]);
      for (int k = 0; k < 3; ++k) (t == 0 ? st.raw_g : st.raw_b)[k] = v[k];
    }
    if (!d.temp.empty()) st.temperature_c = d.temp[i];
    st.g = r.stations.g[i];
    st.b = r.stations.b[i];
    st.angles = r.stations.Angles(i);
    s->stations.push_back(st);
  }
}

}  // namespace

ExportSource LoadExportSource(const std::string& coefficients_path, const ExportOptions& options,
                              const PluginRegistry& plugins, bool need_stations) {
  ExportSource s;
  s.coefficients_path = coefficients_path;
  AppliedModel m = LoadAppliedModel(coefficients_path, plugins, options.force);
  s.warnings = m.warnings;
  s.coefficients = m.coefficients;
  CheckVersion(s.coefficients, coefficients_path, options.force, &s.warnings);
  s.coefficients_sha256 = Sha256Hex(ReadInputFile(coefficients_path, kMaxConfigBytes, "the coefficients file", true));
  s.model_description = ModelDescription(s.coefficients);
  s.terms = StateNormalForm(*m.model, m.params, s.coefficients.temperature);
  s.gravity = m.model->UsesTriad(INCAL_TRIAD_GRAVITY);
  s.magnetic = m.model->UsesTriad(INCAL_TRIAD_MAGNETIC);
  s.axes = AxisMatrix(s.coefficients.axes);
  if (!need_stations) return s;
  s.data_path = options.data_path.empty() ? FitDataPath(coefficients_path) : options.data_path;
  if (s.data_path.empty())
    throw ConfigError(coefficients_path + ": this export needs the fit's stations, and no report.json beside it "
                      "names its data; give the stand data with --data CSV");
  if (!std::filesystem::exists(s.data_path))
    throw ConfigError(s.data_path + ": the fit's stations (" +
                      (options.data_path.empty() ? "as report.json names them" : std::string("--data")) +
                      ") are not there; give the stand data with --data CSV");
  ReadStations(coefficients_path, plugins, options.force, &s);
  return s;
}

std::string ProvenanceLines(const ExportSource& s, const std::string& format, const std::string& comment) {
  std::string out;
  auto line = [&](const std::string& text) { out += comment + text + "\n"; };
  line(std::string("incal ") + INCAL_VERSION + " export --format " + format);
  line("coefficients: " + std::filesystem::path(s.coefficients_path).filename().string() +
       " sha256 " + s.coefficients_sha256);
  line("model: " + s.model_description);
  line("fit status: " + (s.coefficients.status.empty() ? std::string("unknown") : s.coefficients.status));
  if (!s.coefficients.tool.serial.empty()) line("tool serial: " + s.coefficients.tool.serial);
  return out;
}

}  // namespace incal
