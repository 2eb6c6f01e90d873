// Coverage warnings for compare (docs/compare.md, "Coverage warnings"): the
// validation stations (or a schedule the user names) lie outside what the
// fit saw, or their corrected field fails the field-QC limits. A model is
// then judged on extrapolation, and the numbers say less than they seem.
#ifndef INCAL_COVERAGE_H_
#define INCAL_COVERAGE_H_

#include <string>
#include <vector>

#include "fit/fit.h"

namespace incal {

struct CoverageLimits {
  double inclination_deg = 10;  // a validation station this far from every fitted inclination
  double toolface_deg = 30;     // ... toolface (stations not near vertical)
  double azimuth_deg = 30;      // ... azimuth (stations not near vertical)
  double input_margin = 0.05;   // readings/|median| beyond the fitted range, for nonlinear models
  // Field QC of corrected vectors, as fractions of the reference totals and
  // degrees of dip (typical MWD field-acceptance limits).
  double qc_gravity = 0.003, qc_field = 0.006, qc_dip_deg = 0.45;
  std::string schedule_path;           // coverage.schedule: positions the tool will be used at
  std::vector<StandAngles> schedule;   // read from it
};

struct CoverageWarning {
  std::string kind;  // inclination | toolface | azimuth | input-range | field-qc | schedule-*
  double excess = 0;  // how far beyond the limit, in the kind's unit (for summaries: the worst)
  std::string text;
  int folds = 1;  // in a summary: how many folds raised it
};

// Warnings for one fit: validation stations are its holdout stations.
std::vector<CoverageWarning> CoverageWarnings(const FitResult& r, const CoverageLimits& limits);
// Warnings for the positions of limits.schedule against r's fit stations.
std::vector<CoverageWarning> ScheduleWarnings(const FitResult& r, const CoverageLimits& limits);

// Whether a station's corrected field passes the QC limits.
bool PassesFieldQc(const FitResult& r, size_t station, const CoverageLimits& limits);

}  // namespace incal

#endif  // INCAL_COVERAGE_H_
