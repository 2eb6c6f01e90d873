// One calibration as the history database records it (docs/history.md):
// what a complete output set holds, read back from its files, so that a
// record made by `incal fit --record`, by `incal batch` or by `incal history
// import` of an old folder is the same record.
#ifndef INCAL_CALIBRATION_RECORD_H_
#define INCAL_CALIBRATION_RECORD_H_

#include <ctime>
#include <optional>
#include <string>
#include <vector>

namespace incal {

struct RecordedCoefficient {
  std::string name;
  double value = 0;
  std::optional<double> sigma;
  std::string unit, kind;
};

struct CalibrationRecord {
  std::string manifest_sha256;  // identifies the output set: a set is recorded once
  std::string serial, tool_type, operator_name, stand;
  std::string calibrated_at;  // tool.date when given, else when the set was written (UTC, ISO 8601)
  std::string recorded_at;    // when the record was made (UTC)
  std::string incal_version, model, solver, objective, status;
  std::string config_sha256, data_sha256;  // empty: not known (an imported folder)
  std::string output_dir;                  // absolute
  // Angle errors after calibration (degrees, RMS and largest) on the held-out
  // stations, or on the fit's when nothing was held out (validation_split).
  std::string validation_split;
  std::optional<double> dev_rms, rb_rms, azim_rms, dev_max, rb_max, azim_max;
  std::optional<double> qc_gravity_rms, qc_field_rms_nT, qc_dip_rms_deg;  // field QC, corrected - reference
  std::optional<double> reference_gravity, reference_field_nT;
  std::string certificate;  // "pass", "fail" or "" (none)
  std::vector<RecordedCoefficient> coefficients;  // in the model's order
};

// Coefficient `name` of c, or null; `hint` is where it usually is (a model
// lists its coefficients in the same order every time).
const RecordedCoefficient* FindCoefficient(const CalibrationRecord& c, const std::string& name, size_t hint = 0);

// Reads the complete output set in `dir` (verified against its manifest).
// Throws ConfigError naming the folder and what is missing or wrong.
CalibrationRecord ReadCalibrationRecord(const std::string& dir);

// When the calibration in output folder `dir` was made: tool.date when
// given, else when its manifest was written (UTC), else now.
std::string CalibratedAt(const std::string& tool_date, const std::string& dir);

// Now, UTC, "2026-12-21T17:40:00Z".
std::string UtcNow();
// Seconds since the epoch of an ISO date or UTC time ("2026-12-21" or
// "2026-12-21T17:40:00Z"); nullopt when it is neither.
std::optional<std::time_t> ParseUtc(const std::string& iso);

}  // namespace incal

#endif  // INCAL_CALIBRATION_RECORD_H_
