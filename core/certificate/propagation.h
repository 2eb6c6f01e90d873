// What sensor errors do to a survey: the weighting functions (change of
// inclination, azimuth, total gravity, total field and dip per unit of a
// term, SPE 67616), derived numerically from incal's own forward model and
// inverse, and what a set of term magnitudes adds to a survey's 1-sigma
// inclination and azimuth, and to its field-QC bands (docs/certificate.md,
// "Survey uncertainty").
#ifndef INCAL_CERTIFICATE_PROPAGATION_H_
#define INCAL_CERTIFICATE_PROPAGATION_H_

#include <optional>
#include <utility>
#include <vector>

#include "certificate/sensor_terms.h"
#include "geometry/geometry.h"

namespace incal {

// Per unit of the term (its own unit: m/s2, 1, nT, deg), at one attitude:
// inclination and azimuth in radians (empty azimuth where it is undefined),
// |G| in m/s2, |B| in nT, dip in radians.
struct TermWeights {
  double inc = 0;
  std::optional<double> azi;
  double g_total = 0, b_total = 0, dip = 0;
};
// `gravity_unit_per_ms2` converts m/s2 to the field's gravity unit. Central
// differences, forward ones at vertical (where inclination is not smooth).
TermWeights WeightsOf(const SensorTerm& term, const StandAngles& at, const ReferenceField& field,
                      double gravity_unit_per_ms2);

using TermMagnitudes = std::vector<std::pair<const SensorTerm*, double>>;  // independent, 1 sigma

// The reference attitudes: inclination 0 to 90 by 15, azimuth 0 to 315 by
// 45; each figure the RMS over toolface 0 to 330 by 30 (a survey's
// toolface is not known in advance).
struct AttitudeUncertainty {
  double inc_deg = 0, azi_deg = 0;
  double inc_sigma_deg = 0;
  std::optional<double> azi_sigma_deg;  // empty at vertical
};
std::vector<AttitudeUncertainty> SurveyUncertainty(const TermMagnitudes& terms, const ReferenceField& field,
                                                   double gravity_unit_per_ms2);

// 1-sigma of |G| (m/s2), |B| (nT) and dip (deg) at one attitude.
struct FieldSigmas {
  double g_total = 0, b_total = 0, dip_deg = 0;
};
FieldSigmas FieldQcSigmas(const TermMagnitudes& terms, const StandAngles& at, const ReferenceField& field,
                          double gravity_unit_per_ms2);

// Field-QC acceptance bands (k sigma) at each reference attitude, the
// narrowest and widest over toolface.
struct QcBand {
  double inc_deg = 0, azi_deg = 0;
  FieldSigmas low, high;  // k sigma
};
std::vector<QcBand> FieldQcBands(const TermMagnitudes& terms, const ReferenceField& field, double gravity_unit_per_ms2,
                                 double k = 3.0);

}  // namespace incal

#endif  // INCAL_CERTIFICATE_PROPAGATION_H_
