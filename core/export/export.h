// `incal export` (docs/export.md): a calibration in the forms firmware and
// other programs load. Every format starts from the model's normal form
// (plugin_host/normal_form.h) and names the incal version, the coefficients
// file's SHA-256, the model and the fit's status.
#ifndef INCAL_EXPORT_H_
#define INCAL_EXPORT_H_

#include <string>
#include <vector>

#include "export/export_source.h"
#include "io/output_set.h"

namespace incal {

// c, json, imu_tk, ardupilot, csv.
const std::vector<std::string>& ExportFormats();

struct ExportResult {
  std::string format;
  // c: incal_calibration.h, .c and _test.c (a set: `incal export` writes them
  // as one directory); any other format: one file.
  std::vector<OutputFile> files;
  std::vector<std::string> notes;     // for stderr: errors stated, the imu_tk gauge
  std::vector<std::string> warnings;  // --force used, ...
};

// Throws UsageError for an unknown format or an option it does not take;
// otherwise as LoadExportSource, and ConfigError where a format cannot
// express the model (imu_tk, ardupilot without approximate).
ExportResult Export(const std::string& coefficients_path, const std::string& format, const ExportOptions& options,
                    const PluginRegistry& plugins);

}  // namespace incal

#endif  // INCAL_EXPORT_H_
