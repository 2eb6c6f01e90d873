// Drift between calibrations of one tool (docs/history.md): each
// coefficient's change since the tool's previous calibration, with the
// change's sigma from both fits' sigmas, flagged only when it is beyond k
// combined sigmas and beyond a physical limit of its kind, so that noise
// never flags and a real change does; a trend when a coefficient moved the
// same way over the last N calibrations by more than k sigmas in all.
#ifndef INCAL_DRIFT_H_
#define INCAL_DRIFT_H_

#include <optional>
#include <string>
#include <vector>

#include "history/calibration_record.h"

namespace incal {

struct DriftOptions {
  double k_sigma = 4.0;
  int trend_calibrations = 3;  // N
  // Physical limits of a change, by kind (docs/history.md): scale and matrix
  // relative to the coefficient's (the matrix's largest) size; bias and
  // nonlinear relative to the reference total of its triad; angles in degrees.
  double scale_relative = 1e-4;
  double bias_relative = 1e-4;
  double angle_deg = 0.01;
  int overdue_days = 365;  // 0: never overdue
  std::string now;         // UTC ISO time the overdue check is made at (empty: now)
};

// A change of coefficient `coefficient` (its index in the calibration's
// coefficients, which hold its name, value and unit).
struct CoefficientChange {
  size_t coefficient = 0;
  double change = 0;
  std::optional<double> sigma;  // of the change: both sigmas combined
  double limit = 0;             // the physical limit (NaN: none, e.g. temperature terms)
  bool drift = false, trend = false;
};

struct ToolHistory {
  std::string serial;
  std::vector<CalibrationRecord> calibrations;       // in time order
  // [i]: calibration i against i - 1 (empty for 0), in coefficient order;
  // a coefficient the previous calibration does not have (another model) has none.
  std::vector<std::vector<CoefficientChange>> changes;
  bool overdue = false;
  std::vector<std::string> flags;  // one line per flag of the latest calibration, e.g. "B_Bx: drift ..."
  bool flagged() const { return !flags.empty(); }
  const RecordedCoefficient& Of(size_t i, const CoefficientChange& c) const {
    return calibrations[i].coefficients[c.coefficient];
  }
};

// Records in any order (HistoryDb::Calibrations' order, by serial and time,
// is taken as it is): grouped per serial, each tool in time order.
std::vector<ToolHistory> AnalyseDrift(std::vector<CalibrationRecord> records, const DriftOptions& options);

}  // namespace incal

#endif  // INCAL_DRIFT_H_
