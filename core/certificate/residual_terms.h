// What error of each sensor term remains after calibration: the tool code's
// terms fitted by linear least squares to the corrected-minus-reference
// vectors of the validation stations (docs/certificate.md, "Residual
// sensor errors").
#ifndef INCAL_CERTIFICATE_RESIDUAL_TERMS_H_
#define INCAL_CERTIFICATE_RESIDUAL_TERMS_H_

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "certificate/sensor_terms.h"
#include "geometry/geometry.h"

namespace incal {

// Corrected and reference vectors of the stations judged (a triad's are
// ignored when it is not fitted), with each station's stand attitude and
// where it comes from (for the field QC; may be left empty otherwise).
struct ValidationVectors {
  std::vector<Eigen::Vector3d> g, b, g_ref, b_ref;
  std::vector<StandAngles> at;
  std::vector<std::string> where;
};

struct TermEstimate {
  const SensorTerm* term = nullptr;
  // Empty when the stations cannot separate the term from the others.
  std::optional<double> estimate, sigma;  // in the term's unit
};

struct TriadResidual {
  Triad triad = Triad::kGravity;
  size_t rows = 0, terms = 0;  // residual components, terms estimated
  double rms_unexplained = 0;  // per component, after the terms (the triad's unit)
};

struct ResidualTerms {
  std::vector<TermEstimate> terms;  // AllSensorTerms() order, the fitted triads' terms
  std::vector<TriadResidual> triads;
};

// Each triad's terms from its 3 n residual components; the noise level from
// what they leave (sigma^2 = RSS / (rows - terms)). DataError when a triad
// has no more components than terms.
ResidualTerms EstimateResidualTerms(const ValidationVectors& v, bool gravity, bool magnetic,
                                    double gravity_unit_per_ms2);

}  // namespace incal

#endif  // INCAL_CERTIFICATE_RESIDUAL_TERMS_H_
