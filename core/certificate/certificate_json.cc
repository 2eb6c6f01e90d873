#include "certificate/certificate_json.h"

#include "base/json_writer.h"
#include "certificate/certificate_html.h"
#include "certificate/certificate_pdf.h"
#include "incal/version.h"

namespace incal {
namespace {

void WriteRecord(JsonWriter& j, const Certificate& c, const FitResult& r) {
  const ToolMetadata& tool = r.config.tool;
  j.Key("tool").BeginObject().Key("serial").Value(tool.serial).Key("type").Value(tool.type).EndObject();
  const ReferenceField& ref = r.evaluation.reference;
  j.Key("stand").BeginObject().Key("name").Value(tool.stand).Key("location").Value(r.config.certificate.location);
  j.Key("gravity").Value(ref.gravity).Key("field_nT").Value(ref.field_nT).Key("dip_deg").Value(ref.dip_deg);
  j.Key("declination_deg").Value(ref.declination_deg).EndObject();
  j.Key("date").Value(tool.date).Key("operator").Value(tool.operator_name).Key("incal_version").Value(INCAL_VERSION);
  j.Key("model").Value(r.model->name()).Key("dataset").Value(r.data->path);
  j.Key("sha256").BeginObject().Key("config").Value(c.config_sha256).Key("data").Value(c.data_sha256);
  j.Key("coefficients").Value(c.coefficients_sha256).EndObject();
  j.Key("tool_code").BeginObject().Key("file").Value(c.tool_code.path).Key("name").Value(c.tool_code.name);
  j.Key("source").Value(c.tool_code.source).EndObject();
  j.Key("criterion").BeginObject().Key("bound").Value(c.bound_level).Key("z").Value(c.z);
  j.Key("fraction").Value(c.fraction).EndObject();
}

void WriteTerms(JsonWriter& j, const Certificate& c) {
  j.Key("terms").BeginArray();
  for (const CertificateTerm& t : c.terms) {
    j.BeginObject().Key("name").Value(t.term->name).Key("what").Value(t.term->what).Key("unit").Value(t.term->unit);
    j.Key("estimate").Value(t.estimate).Key("sigma").Value(t.sigma).Key("bound").Value(t.bound);
    j.Key("tool_code_sigma").Value(t.tool_code_sigma).Key("tolerance").Value(t.tolerance);
    j.Key("verdict").Value(ToString(t.verdict)).EndObject();
  }
  j.EndArray();
  j.Key("unexplained").BeginArray();
  for (const TriadResidual& t : c.triads) {
    j.BeginObject().Key("triad").Value(ToString(t.triad)).Key("components").Value(t.rows);
    j.Key("terms").Value(t.terms).Key("rms").Value(t.rms_unexplained).EndObject();
  }
  j.EndArray();
}

void WriteUncertainty(JsonWriter& j, const Certificate& c) {
  j.Key("survey_uncertainty").BeginArray();  // 1 sigma, degrees, RMS over toolface
  for (size_t i = 0; i < c.budget_uncertainty.size(); ++i) {
    const AttitudeUncertainty& b = c.budget_uncertainty[i];
    j.BeginObject().Key("inc_deg").Value(b.inc_deg).Key("azi_deg").Value(b.azi_deg);
    if (i < c.tool_uncertainty.size()) {
      const AttitudeUncertainty& t = c.tool_uncertainty[i];
      j.Key("tool").BeginObject().Key("inc").Value(t.inc_sigma_deg).Key("azi").Value(t.azi_sigma_deg).EndObject();
    }
    j.Key("tool_code").BeginObject().Key("inc").Value(b.inc_sigma_deg).Key("azi").Value(b.azi_sigma_deg).EndObject();
    j.EndObject();
  }
  j.EndArray();
  j.Key("qc_bands").BeginArray();  // 3 sigma over toolface: narrowest, widest
  for (const QcBand& q : c.qc_bands) {
    j.BeginObject().Key("inc_deg").Value(q.inc_deg).Key("azi_deg").Value(q.azi_deg);
    j.Key("g_total_ms2").BeginArray().Value(q.low.g_total).Value(q.high.g_total).EndArray();
    j.Key("b_total_nT").BeginArray().Value(q.low.b_total).Value(q.high.b_total).EndArray();
    j.Key("dip_deg").BeginArray().Value(q.low.dip_deg).Value(q.high.dip_deg).EndArray().EndObject();
  }
  j.EndArray();
}

void WriteValidation(JsonWriter& j, const Certificate& c, const FitResult& r) {
  j.Key("validation").BeginObject().Key("kind").Value(c.validation).Key("stations").Value(c.validation_stations);
  const AngleErrorStats& a = r.evaluation.after_holdout;
  for (const auto& [name, s] : {std::pair<const char*, const SummaryStats*>{"inc", &a.inc}, {"tf", &a.tf}, {"azi", &a.azi}})
    j.Key(name).BeginObject().Key("n").Value(s->n).Key("rms").Value(s->rms).Key("max_abs").Value(s->max_abs).EndObject();
  j.Key("qc").BeginObject().Key("stations").Value(c.qc.stations).Key("outside").Value(c.qc.outside);
  j.Key("worst").Value(c.qc.worst).Key("pass").Value(c.qc.pass()).EndObject();
  j.EndObject();
}

}  // namespace

std::string CertificateJson(const Certificate& c, const FitResult& r) {
  JsonWriter j;
  j.BeginObject().Key("verdict").Value(c.pass() ? "pass" : "fail");
  j.Key("failed").BeginArray();
  for (const std::string& f : c.failed) j.Value(f);
  j.EndArray().Key("notes").BeginArray();
  for (const std::string& n : c.notes) j.Value(n);
  j.EndArray();
  WriteRecord(j, c, r);
  WriteValidation(j, c, r);
  WriteTerms(j, c);
  WriteUncertainty(j, c);
  j.EndObject();
  return j.str();
}

std::vector<OutputFile> CertificateFiles(const Certificate& c, const FitResult& r) {
  std::vector<OutputFile> files;
  files.emplace_back("certificate.json", CertificateJson(c, r));
  std::string html = CertificateHtml(c, r);
  if (std::optional<std::string> pdf = PrintToPdf(html)) files.emplace_back("certificate.pdf", std::move(*pdf));
  files.emplace_back("certificate.html", std::move(html));
  return files;
}

}  // namespace incal
