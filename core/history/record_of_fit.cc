#include "history/record_of_fit.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "base/number_text.h"
#include "incal/version.h"
#include "outputs/fit_outputs.h"

namespace incal {

namespace {

// A report.json number as the file holds it (%.12g; null when not finite).
std::optional<double> AsReported(double v) {
  if (!std::isfinite(v)) return std::nullopt;
  return std::strtod(FormatG(v, 12).c_str(), nullptr);
}
std::optional<double> AsReported(const SummaryStats& s, double SummaryStats::*field) {
  return s.n ? AsReported(s.*field) : std::nullopt;
}

}  // namespace

CalibrationRecord RecordOfFit(const FitResult& r, const std::string& certificate, const std::string& manifest_sha256,
                              const std::string& output_dir) {
  CalibrationRecord c;
  c.manifest_sha256 = manifest_sha256;
  c.output_dir = std::filesystem::absolute(output_dir).lexically_normal().string();
  // coefficients.yaml's content (its numbers to 17 digits: exact).
  const CoefficientsFile file = ToCoefficientsFile(r);
  c.serial = file.tool.serial;
  c.tool_type = file.tool.type;
  c.operator_name = file.tool.operator_name;
  c.stand = file.tool.stand;
  c.recorded_at = UtcNow();
  c.calibrated_at = CalibratedAt(file.tool.date, c.output_dir);
  c.coefficients.reserve(file.parameters.size());
  for (const auto& p : file.parameters) c.coefficients.push_back({p.name, p.value, p.sigma, p.unit, p.kind});
  if (file.reference.has_gravity) c.reference_gravity = file.reference.gravity;
  if (file.reference.has_field) c.reference_field_nT = file.reference.field_nT;
  // report.json's content.
  c.status = ToString(r.status);
  c.incal_version = INCAL_VERSION;
  c.model = r.model->name();
  c.solver = r.prepared.solver;
  c.objective = ToString(r.config.objective.kind);
  const FitEvaluation& e = r.evaluation;
  const bool holdout = e.after_holdout.inc.n > 0;
  const AngleErrorStats& a = holdout ? e.after_holdout : e.after_fit;
  const bool mag = r.model->UsesTriad(INCAL_TRIAD_MAGNETIC);
  c.validation_split = holdout ? "holdout" : "fit";
  c.dev_rms = AsReported(a.inc, &SummaryStats::rms);
  c.rb_rms = AsReported(a.tf, &SummaryStats::rms);
  c.dev_max = AsReported(a.inc, &SummaryStats::max_abs);
  c.rb_max = AsReported(a.tf, &SummaryStats::max_abs);
  if (mag) {
    c.azim_rms = AsReported(a.azi, &SummaryStats::rms);
    c.azim_max = AsReported(a.azi, &SummaryStats::max_abs);
  }
  c.qc_gravity_rms = AsReported(e.qc_after.gravity_total, &SummaryStats::rms);
  if (mag) {
    c.qc_field_rms_nT = AsReported(e.qc_after.field_total, &SummaryStats::rms);
    c.qc_dip_rms_deg = AsReported(e.qc_after.dip, &SummaryStats::rms);
  }
  c.certificate = certificate;
  return c;
}

}  // namespace incal
