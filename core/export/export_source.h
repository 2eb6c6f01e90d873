// What every export format starts from (docs/export.md): the checked
// coefficients file, its model's normal form with temperature terms, the
// provenance each export names, and, where a format needs them, the fit's
// stations corrected by incal's own evaluation (`incal apply`).
#ifndef INCAL_EXPORT_SOURCE_H_
#define INCAL_EXPORT_SOURCE_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "geometry/geometry.h"
#include "outputs/coefficients_file.h"
#include "plugin_host/normal_form.h"
#include "plugin_host/plugin_registry.h"

namespace incal {

struct ExportOptions {
  std::string data_path;  // the fit's stations; empty: the dataset its report.json names
  bool force = false;     // a fit that did not converge, an edited file, another incal version
  bool single_precision = false;  // c: float32
  bool approximate = false;       // ardupilot: the closest expressible form
};

// One station as the tool reports it (the data's columns, before the axis
// mapping) and as incal corrects it.
struct ExportStation {
  std::string name;
  double raw_g[3] = {0, 0, 0}, raw_b[3] = {0, 0, 0};
  double temperature_c = 0;
  Eigen::Vector3d g = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero();
  ComputedAngles angles;
};

struct ExportSource {
  std::string coefficients_path;
  std::string coefficients_sha256;  // of the file's bytes
  CoefficientsFile coefficients;
  std::string model_description;    // plugin and options, e.g. "polynomial (order: 3)"
  NormalFormTerms terms;
  bool gravity = false, magnetic = false;
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  // tool = axes * raw
  std::string data_path;            // empty: no stations read
  std::vector<ExportStation> stations;
  std::vector<std::string> warnings;
};

// Reads and checks everything; `need_stations` also reads and corrects the
// fit's stations. Throws ConfigError (a model without the normal form, a
// file from another incal version without `force`, no stations where they
// are needed), DataError or PluginError, each naming the file or model.
ExportSource LoadExportSource(const std::string& coefficients_path, const ExportOptions& options,
                              const PluginRegistry& plugins, bool need_stations);

// The first lines every export carries, each prefixed with `comment`.
std::string ProvenanceLines(const ExportSource& s, const std::string& format, const std::string& comment);

}  // namespace incal

#endif  // INCAL_EXPORT_SOURCE_H_
