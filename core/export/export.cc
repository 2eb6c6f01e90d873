#include "export/export.h"

#include <algorithm>
#include <cstdio>

#include "base/errors.h"
#include "base/text_match.h"
#include "export/c_export.h"
#include "export/data_exports.h"
#include "export/peer_exports.h"

namespace incal {

namespace {

void CheckOptions(const std::string& format, const ExportOptions& o) {
  const auto& formats = ExportFormats();
  if (std::find(formats.begin(), formats.end(), format) == formats.end()) {
    std::string list;
    for (const auto& f : formats) list += (list.empty() ? "" : ", ") + f;
    throw UsageError("--format: unknown export format '" + format + "'" + DidYouMean(format, formats) +
                     " (valid: " + list + ")");
  }
  if (o.single_precision && format != "c") throw UsageError("--float: only for --format c");
  if (o.approximate && format != "ardupilot") throw UsageError("--approximate: only for --format ardupilot");
}

std::string SingleFileName(const std::string& format) {
  if (format == "json") return "incal_calibration.json";
  if (format == "csv") return "coefficients.csv";
  if (format == "imu_tk") return "acc_imu_tk.calib";
  return "incal_calibration.param";
}

}  // namespace

const std::vector<std::string>& ExportFormats() {
  static const std::vector<std::string> formats = {"c", "json", "imu_tk", "ardupilot", "csv"};
  return formats;
}

ExportResult Export(const std::string& coefficients_path, const std::string& format, const ExportOptions& options,
                    const PluginRegistry& plugins) {
  CheckOptions(format, options);
  const bool need_stations = format == "c" || (format == "ardupilot" && options.approximate);
  const ExportSource s = LoadExportSource(coefficients_path, options, plugins, need_stations);
  ExportResult r;
  r.format = format;
  r.warnings = s.warnings;
  if (format == "c") {
    CExport c = ExportC(s, options.single_precision);
    r.files = std::move(c.files);
    if (options.single_precision) {
      char buf[300];
      std::snprintf(buf, sizeof buf,
                    "float32: worst difference from incal over %zu stations: gravity %.3g, field %.3g (relative); "
                    "inc %.3g, tf %.3g, azi %.3g deg",
                    s.stations.size(), c.single.gravity_relative, c.single.field_relative, c.single.inc_deg,
                    c.single.tf_deg, c.single.azi_deg);
      r.notes.push_back(buf);
    }
    return r;
  }
  std::string text;
  if (format == "json") text = ExportJson(s);
  if (format == "csv") text = ExportCsv(s);
  if (format == "imu_tk") text = ExportImuTk(s, &r.notes);
  if (format == "ardupilot") {
    ApproximationError e;
    text = ExportArduPilot(s, options.approximate, &e, &r.notes);
  }
  r.files.emplace_back(SingleFileName(format), text);
  return r;
}

}  // namespace incal
