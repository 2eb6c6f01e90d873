// The calibration certificate: does the tool, as calibrated, meet its tool
// code? The residual sensor errors on the validation stations against the
// tool code's tolerances, the field QC on the same stations, what the tool
// adds to a survey's uncertainty beside the tool code's budget, the field-QC
// bands the tool code implies, and what it was computed from
// (docs/certificate.md).
#ifndef INCAL_CERTIFICATE_CERTIFICATE_H_
#define INCAL_CERTIFICATE_CERTIFICATE_H_

#include <optional>
#include <string>
#include <vector>

#include "certificate/propagation.h"
#include "certificate/residual_terms.h"
#include "certificate/tool_code.h"
#include "fit/fit.h"

namespace incal {

enum class TermVerdict { kPass, kFail, kNotSeparable, kNotInToolCode };
const char* ToString(TermVerdict v);  // pass | fail | not separable | not in tool code

struct CertificateTerm {
  const SensorTerm* term = nullptr;
  std::optional<double> estimate, sigma, bound;  // bound: |estimate| + z sigma at the certificate's level
  std::optional<double> tool_code_sigma, tolerance;
  bool tolerance_from_tool_code = false;  // the term's own tolerance, not fraction x sigma
  TermVerdict verdict = TermVerdict::kNotInToolCode;
};

// Field QC of the validation stations against the bands the tool code
// implies at each station's attitude (3 sigma).
struct CertificateQc {
  size_t stations = 0, outside = 0;
  std::string worst;  // the station farthest outside (relative to its band), when any
  bool pass() const { return outside == 0; }
};

struct Certificate {
  std::vector<std::string> failed;  // "MBX: bound 212 nT > tolerance 70 nT", the QC, or why nothing was judged
  bool pass() const { return failed.empty(); }
  // A triad whose scatter no term explains exceeds the tool code's 1-sigma
  // bias: the model does not describe the sensors, the bounds are wide for it.
  std::vector<std::string> notes;
  ToolCode tool_code;
  double bound_level = 0.95, fraction = 1.0, z = 1.645;
  size_t validation_stations = 0;
  std::string validation;  // "holdout", or the kind and its folds: "kfold, 5 folds"
  std::vector<CertificateTerm> terms;
  std::vector<TriadResidual> triads;
  CertificateQc qc;
  // Survey uncertainty: the residual terms at their bounds (the tool), and
  // the tool code's magnitudes (the budget), at the same attitudes.
  std::vector<AttitudeUncertainty> tool_uncertainty, budget_uncertainty;
  std::vector<QcBand> qc_bands;  // 3 sigma, from the tool code
  // Traceability: SHA-256 of the config file, the dataset file and the
  // coefficients as written (empty when there is no file).
  std::string config_sha256, data_sha256, coefficients_sha256;
};

// The certificate of a fit whose config has a certificate section.
// ConfigError naming the key for a tool code that does not suit the fit (a
// triad the dataset lacks) or a fit without validation stations; the tool
// code's own errors name its file. A fit that is not usable (status not
// converged) gets a failed certificate saying so, without estimates.
// With certificate.validation of a kind with folds, each fold is fitted
// without its stations by `plugins` (the fit's config otherwise), and the
// folds' stations are pooled; a fold whose fit is not usable fails the
// certificate, saying which.
Certificate Certify(const FitResult& result, const std::string& coefficients_yaml, const PluginRegistry& plugins);

// What failed, by name: "MBX ASZ field QC" (a fleet's summary column).
std::string FailedNames(const Certificate& certificate);
// The verdict and the failed terms, for the fit's summary on stdout.
std::string CertificateSummary(const Certificate& certificate);

// Exit code of a fit with its certificate (docs/cli.md): the fit's own when
// it is not 0, else kExitCertificateFailed for a failed certificate.
int CertificateExitCode(const FitResult& result, const Certificate& certificate);

}  // namespace incal

#endif  // INCAL_CERTIFICATE_CERTIFICATE_H_
