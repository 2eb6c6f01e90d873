#include "certificate/certificate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>

#include "base/errors.h"
#include "base/sha256.h"
#include "fit/validation.h"

namespace incal {
namespace {

constexpr double kStandardGravity = 9.80665;

// z with P(Z < z) = level for a standard normal Z (bisection on erfc).
double NormalQuantile(double level) {
  double lo = -10, hi = 10;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (0.5 * std::erfc(-mid / std::sqrt(2.0)) < level ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

std::string Figure(double v, const char* unit) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3g %s", v, unit);
  return buf;
}

void CheckToolCodeSuitsFit(const ToolCode& code, const FitResult& r, bool ug, bool ub) {
  const std::string at = r.config.config_path + ": certificate.toolcode: " + code.path + ": ";
  if (code.has_magnetic && !ub)
    throw ConfigError(at + "has magnetometer terms, and the dataset has no magnetometer; use a tool code with the "
                           "accelerometer terms (AB*, AS*) only");
  if (code.has_gravity && !ug)
    throw ConfigError(at + "has accelerometer terms, and the dataset has no accelerometer; use a tool code with the "
                           "magnetometer terms (MB*, MS*, MM*) only");
}

void CheckHasAngles(const FitResult& r) {
  if (!r.data->has_angles)
    throw ConfigError(r.config.config_path + ": certificate: the dataset has no stand angles (inc, tf, azi); the "
                      "certificate judges corrected vectors against the stand's");
}

// The held-out stations of r, appended to *v.
void AddHeldOut(const FitResult& r, ValidationVectors* v) {
  const Dataset& d = *r.data;
  const ReferenceField& ref = r.evaluation.reference;
  for (size_t s = 0; s < d.size(); ++s) {
    if (!r.prepared.is_holdout[s]) continue;
    v->g.push_back(r.evaluation.after.g[s]);
    v->b.push_back(r.evaluation.after.b[s]);
    v->g_ref.push_back(ForwardGravity(d.angles[s], ref));
    v->b_ref.push_back(ForwardMagnetic(d.angles[s], ref));
    v->at.push_back(d.angles[s]);
    v->where.push_back(d.station[s] + " (" + d.Where(s) + ")");
  }
}

// certificate.validation with folds: each fold fitted without its stations,
// the folds' stations pooled. A fold that is not usable is a line of *failed.
ValidationVectors OutOfFold(const FitResult& full, const PluginRegistry& plugins, std::string* what,
                            std::vector<std::string>* failed) {
  const ValidationSpec& spec = full.config.certificate.validation;
  const std::vector<Fold> folds =
      MakeFolds(spec, *full.data, full.config.holdout, full.config.config_path + ": certificate.validation");
  ValidationVectors v;
  for (const Fold& f : folds) {
    FitConfig fc = full.config;
    fc.certificate = CertificateSpec();
    fc.holdout = HoldoutSpec();
    fc.holdout.kind = HoldoutSpec::kMask;
    fc.holdout.mask = f.validation;
    const FitResult r = Fit(fc, plugins, full.data);
    if (r.ExitCode() != kExitSuccess)
      failed->push_back("fold " + f.name + ": its fit is not usable (" + ToString(r.status) + "): " + r.status_message);
    else
      AddHeldOut(r, &v);
  }
  *what = std::string(ToString(spec.kind)) + ", " + std::to_string(folds.size()) + " folds";
  return v;
}

// Each term against its tolerance.
void JudgeTerms(const ResidualTerms& res, Certificate* c) {
  for (const TermEstimate& e : res.terms) {
    CertificateTerm t;
    t.term = e.term;
    t.estimate = e.estimate, t.sigma = e.sigma;
    if (const ToolCodeTerm* code = c->tool_code.Find(e.term->name)) {
      t.tool_code_sigma = code->sigma;
      t.tolerance = code->tolerance ? *code->tolerance : c->fraction * code->sigma;
      t.tolerance_from_tool_code = code->tolerance.has_value();
    }
    if (e.estimate) t.bound = std::fabs(*e.estimate) + c->z * *e.sigma;
    if (!t.tolerance) {
      t.verdict = TermVerdict::kNotInToolCode;
    } else if (!t.bound) {
      t.verdict = TermVerdict::kNotSeparable;
    } else if (*t.bound <= *t.tolerance) {
      t.verdict = TermVerdict::kPass;
    } else {
      t.verdict = TermVerdict::kFail;
      c->failed.push_back(std::string(e.term->name) + ": bound " + Figure(*t.bound, e.term->unit) + " > tolerance " +
                          Figure(*t.tolerance, e.term->unit) + " (estimate " + Figure(*e.estimate, e.term->unit) +
                          ", sigma " + Figure(*e.sigma, e.term->unit) + ")");
    }
    c->terms.push_back(t);
  }
}

// The validation stations' |G|, |B| and dip against 3 sigma of the tool
// code at each station's attitude.
CertificateQc JudgeFieldQc(const ValidationVectors& v, const ReferenceField& ref, const TermMagnitudes& code,
                           double conv, bool ug, bool ub) {
  CertificateQc qc;
  double worst = 1;
  for (size_t s = 0; s < v.g.size(); ++s) {
    ++qc.stations;
    const FieldSigmas band = FieldQcSigmas(code, v.at[s], ref, conv);
    const FieldValues f = FieldOf(v.g[s], v.b[s]);
    double ratio = 0;
    if (ug) ratio = std::max(ratio, std::fabs(f.g_total - ref.gravity) / conv / (3 * band.g_total));
    if (ub) ratio = std::max(ratio, std::fabs(f.b_total - ref.field_nT) / (3 * band.b_total));
    if (ug && ub && f.dip_deg) ratio = std::max(ratio, std::fabs(*f.dip_deg - ref.dip_deg) / (3 * band.dip_deg));
    if (!(ratio <= 1)) {
      ++qc.outside;
      if (!(ratio <= worst)) {
        worst = ratio;
        qc.worst = v.where[s] + " at " + Figure(ratio, "x") + " its 3-sigma band";
      }
    }
  }
  return qc;
}

TermMagnitudes CodeMagnitudes(const ToolCode& code, bool ug, bool ub) {
  TermMagnitudes m;
  for (const ToolCodeTerm& t : code.terms)
    if (t.term->triad == Triad::kGravity ? ug : ub) m.emplace_back(t.term, t.sigma);
  return m;
}

// The tool's terms at their bounds; a term the stations cannot separate at
// the tool code's magnitude (nothing better is known of it).
TermMagnitudes ToolMagnitudes(const Certificate& c) {
  TermMagnitudes m;
  for (const CertificateTerm& t : c.terms) {
    if (t.bound) m.emplace_back(t.term, *t.bound);
    else if (t.tool_code_sigma) m.emplace_back(t.term, *t.tool_code_sigma);
  }
  return m;
}

// Scatter no term explains, larger than the tool code's own 1-sigma bias of
// the triad: no sensor term of the code describes it (a response the model
// misses, or stand positions off), and every bound is wide for it.
void NoteUnexplained(double conv, Certificate* c) {
  for (const TriadResidual& t : c->triads) {
    const bool g = t.triad == Triad::kGravity;
    double bias = 0;
    for (const ToolCodeTerm& k : c->tool_code.terms)
      if (k.term->triad == t.triad && k.term->kind == TermKind::kBias) bias = std::max(bias, k.sigma);
    const double rms = g ? t.rms_unexplained / conv : t.rms_unexplained;  // m/s2 or nT
    if (!(bias > 0) || !(rms > bias)) continue;
    char buf[400];
    std::snprintf(buf, sizeof buf,
                  "%s: the terms leave %.3g %s RMS per component unexplained, more than the tool code's 1-sigma "
                  "bias (%.3g %s): the model does not describe these sensors (see incal compare) or stand "
                  "positions are off, and every bound is wide for it",
                  ToString(t.triad), rms, g ? "m/s2" : "nT", bias, g ? "m/s2" : "nT");
    c->notes.push_back(buf);
  }
}

}  // namespace

const char* ToString(TermVerdict v) {
  switch (v) {
    case TermVerdict::kPass: return "pass";
    case TermVerdict::kFail: return "fail";
    case TermVerdict::kNotSeparable: return "not separable";
    case TermVerdict::kNotInToolCode: return "not in tool code";
  }
  return "?";
}

Certificate Certify(const FitResult& r, const std::string& coefficients_yaml, const PluginRegistry& plugins) {
  const CertificateSpec& spec = r.config.certificate;
  Certificate c;
  c.tool_code = ReadToolCode(spec.toolcode);
  c.bound_level = spec.bound, c.fraction = spec.fraction, c.z = NormalQuantile(spec.bound);
  const bool ug = r.evaluation.after.gravity && r.data->has_gravity, ub = r.evaluation.after.magnetic;
  CheckToolCodeSuitsFit(c.tool_code, r, ug, ub);
  CheckHasAngles(r);
  const ReferenceField& ref = r.evaluation.reference;
  const double conv = ref.gravity / kStandardGravity;
  const TermMagnitudes code = CodeMagnitudes(c.tool_code, ug, ub);
  c.config_sha256 = FileSha256(r.config.config_path);
  c.data_sha256 = FileSha256(r.data->path);
  c.coefficients_sha256 = Sha256Hex(coefficients_yaml);
  c.budget_uncertainty = SurveyUncertainty(code, ref, conv);
  c.qc_bands = FieldQcBands(code, ref, conv);
  if (r.status != FitStatus::kConverged) {
    c.failed.push_back("the fit is not usable (" + std::string(ToString(r.status)) + "): " + r.status_message);
    return c;
  }
  ValidationVectors v;
  c.validation = "holdout";
  if (spec.validation.kind == ValidationKind::kHoldout) {
    AddHeldOut(r, &v);
  } else {
    v = OutOfFold(r, plugins, &c.validation, &c.failed);
    if (!c.failed.empty()) return c;
  }
  c.validation_stations = v.g.size();
  if (v.g.empty())
    throw ConfigError(r.config.Where("evaluation.holdout") +
                      ": the certificate is computed on the validation (held-out) stations, and there are none; "
                      "hold some out, e.g. evaluation.holdout: {every: 5}, or set certificate.validation: kfold");
  const ResidualTerms res = EstimateResidualTerms(v, ug, ub, conv);
  c.triads = res.triads;
  NoteUnexplained(conv, &c);
  JudgeTerms(res, &c);
  c.qc = JudgeFieldQc(v, ref, code, conv, ug, ub);
  if (!c.qc.pass())
    c.failed.push_back("field QC: " + std::to_string(c.qc.outside) + " of " + std::to_string(c.qc.stations) +
                       " validation stations outside the tool code's 3-sigma bands; worst " + c.qc.worst);
  c.tool_uncertainty = SurveyUncertainty(ToolMagnitudes(c), ref, conv);
  return c;
}

std::string FailedNames(const Certificate& c) {
  std::string out;
  for (const std::string& f : c.failed) out += (out.empty() ? "" : " ") + f.substr(0, f.find(':'));
  return out;
}

std::string CertificateSummary(const Certificate& c) {
  std::string out = "certificate (" + (c.tool_code.name.empty() ? c.tool_code.path : c.tool_code.name) + ", " +
                    std::to_string(c.validation_stations) + " validation stations): " + (c.pass() ? "PASS" : "FAIL") +
                    "\n";
  for (const std::string& f : c.failed) out += "  failed: " + f + "\n";
  for (const std::string& n : c.notes) out += "  note: " + n + "\n";
  return out;
}

int CertificateExitCode(const FitResult& r, const Certificate& c) {
  const int fit = r.ExitCode();
  if (fit != kExitSuccess) return fit;
  return c.pass() ? kExitSuccess : kExitCertificateFailed;
}

}  // namespace incal
