// Corrected vectors, angles and their errors per station, and what is
// summarised from them (field QC, residual RMS, the largest residuals).
#ifndef INCAL_STATION_RESULTS_H_
#define INCAL_STATION_RESULTS_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "data/dataset.h"
#include "data/triad.h"
#include "geometry/geometry.h"
#include "geometry/statistics.h"
#include "plugin_host/model.h"
#include "plugin_host/temperature_terms.h"

namespace incal {

struct FieldQc {
  SummaryStats gravity_total, field_total, dip;  // |G| - G, |B| - B, dip_meas - dip
};

// Corrected vectors and angles of every station for one coefficient vector.
struct StationResults {
  std::vector<Eigen::Vector3d> g, b;  // zero without the triad
  bool gravity = true, magnetic = false;
  double declination_deg = 0;  // added to computed (magnetic) azimuths: they are reported as true
  std::vector<StationErrors> errors;  // when the data has stand angles and an accelerometer
  // Computed angles of station s, recomputed on demand rather than stored
  // (72 bytes per station saved on large fits).
  ComputedAngles Angles(size_t s) const { return CorrectedAngles(g[s], b[s], magnetic, declination_deg); }

  // The angles of corrected vectors, azimuth made true with the declination.
  static ComputedAngles CorrectedAngles(const Eigen::Vector3d& g, const Eigen::Vector3d& b, bool magnetic,
                                        double declination_deg) {
    ComputedAngles a = magnetic ? InverseAngles(g, b) : InverseAngles(g);
    if (a.azi_deg && declination_deg != 0) a.azi_deg = WrapDegrees360(*a.azi_deg + declination_deg);
    return a;
  }
};

struct FlaggedResidual {
  std::string station;
  Triad triad = Triad::kGravity;
  double normalised = 0;  // |corrected - reference| / per-component noise level
  bool holdout = false;
  size_t index = 0;  // in the dataset
};

// Evaluates a model on every station of a dataset; angle errors against the
// stand angles where the data has them. With temperature terms, params is
// the expanded vector [p0; p1; p2]. On `threads` threads: each station's
// results go into its own slot.
StationResults EvaluateStations(const Model& model, const std::vector<double>& params, const Dataset& data,
                                const ReferenceField& ref, double min_inc_deg,
                                const TemperatureTerms* temperature = nullptr, int threads = 1);

FieldQc ComputeQc(const StationResults& r, const ReferenceField& ref, bool magnetic);

// Field QC station by station: |G| - G, |B| - B and the dip error (the
// magnitude of the triads present; the dip with both and `magnetic`).
class QcAccumulator {
 public:
  QcAccumulator(const ReferenceField& ref, bool gravity, bool magnetic)
      : ref_(ref), gravity_(gravity), magnetic_(magnetic) {}
  void Add(const Eigen::Vector3d& g, const Eigen::Vector3d& b);
  // The same from a station's computed angles, whose totals and dip are
  // those Add would compute (with the accelerometer, and the magnetometer
  // when the QC has it).
  void Add(const ComputedAngles& a);
  FieldQc Result() const;

 private:
  ReferenceField ref_;
  bool gravity_, magnetic_;
  StatsAccumulator g_, b_, dip_;
};

// What a fit keeps of the uncalibrated state: the angle errors and field QC
// of EvaluateStations, without holding the corrected vectors.
struct StationErrorsAndQc {
  std::vector<StationErrors> errors;
  FieldQc qc;
};
StationErrorsAndQc EvaluateErrorsAndQc(const Model& model, const std::vector<double>& params, const Dataset& data,
                                       const ReferenceField& ref, double min_inc_deg,
                                       const TemperatureTerms* temperature, bool magnetic_qc);

// Each station's residual against the reference, in one pass (the stand's
// directions computed once per station):
// - normalised_g/_b: per station, |corrected - reference| of the triad in
//   units of its noise level (per component, 1.4826 MAD over the fit
//   stations): for clean data a chi distribution with 3 degrees of freedom
//   (mean 1.6, 99.9% below 4.0). Empty when the triad is not evaluated or
//   noise-free. by_vector false (the invariant objective):
//   | |corrected| - total | in units of the magnitude's noise level
//   (half-normal: 99.9% below 3.3).
// - rms_g/_b: the per-component RMS of corrected minus reference over the
//   fit stations, in physical units (by_vector false: of |corrected| - total).
// - far: the first fit station whose residual exceeds half the field.
// The sums are the same on any number of threads (fixed chunks, in order).
struct ReferenceResiduals {
  std::vector<float> normalised_g, normalised_b;
  double rms_g = 0, rms_b = 0;
  bool has_far = false;
  size_t far_station = 0;
  double far_fraction = 0;  // |residual| / total
  bool far_gravity = true;
};
struct ResidualOptions {
  bool gravity = true, magnetic = true;  // the triads to judge (each where the data and results have it)
  bool by_vector = true;                 // against the stand's vectors, else by magnitude alone
  int threads = 1;
};
ReferenceResiduals ResidualsAgainstReference(const StationResults& r, const Dataset& d, const ReferenceField& ref,
                                             const std::vector<bool>& holdout, ResidualOptions options);

// The stations of largest normalised residual (either triad), largest first,
// at most `count`, of those above `above`.
std::vector<FlaggedResidual> LargestResiduals(const std::vector<float>& norm_g, const std::vector<float>& norm_b,
                                              const Dataset& d, const std::vector<bool>& holdout, size_t count,
                                              double above = -1.0);

}  // namespace incal

#endif  // INCAL_STATION_RESULTS_H_
