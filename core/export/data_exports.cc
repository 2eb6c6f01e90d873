// json and csv: the normal form and the coefficient table as data.
#include "export/data_exports.h"

#include <cstdio>

#include "base/csv_text.h"
#include "base/json_writer.h"
#include "incal/version.h"

namespace incal {

namespace {

const char* AlignmentName(uint32_t form) {
  return form == INCAL_ALIGNMENT_EXACT ? "exact" : form == INCAL_ALIGNMENT_SMALL_ANGLE ? "small-angle" : "none";
}

void Numbers(JsonWriter& j, const double* v, size_t n) {
  j.BeginArray();
  for (size_t i = 0; i < n; ++i) j.ExactValue(v[i]);
  j.EndArray();
}

// Each term as an array over temperature powers: [k] multiplies (T - T0)^k.
void TriadTerms(JsonWriter& j, const ExportSource& s, int t, const char* unit) {
  const uint32_t power = s.terms.by_power[0].triad[t].power;
  j.BeginObject().Key("corrected_unit").Value(unit).Key("power").Value(static_cast<long>(power));
  j.Key("poly").BeginArray();
  for (const auto& nf : s.terms.by_power) {
    j.BeginArray();
    for (uint32_t k = 0; k <= power; ++k) Numbers(j, nf.triad[t].poly[k], 3);
    j.EndArray();
  }
  j.EndArray().Key("matrix").BeginArray();
  for (const auto& nf : s.terms.by_power) Numbers(j, nf.triad[t].matrix, 9);
  j.EndArray().Key("bias").BeginArray();
  for (const auto& nf : s.terms.by_power) Numbers(j, nf.triad[t].bias, 3);
  j.EndArray().EndObject();
}

}  // namespace

std::string ExportJson(const ExportSource& s) {
  const CoefficientsFile& c = s.coefficients;
  JsonWriter j;
  j.BeginObject();
  j.Key("format").Value("incal normal form").Key("format_version").Value(1L);
  j.Key("incal_version").Value(INCAL_VERSION).Key("coefficients_sha256").Value(s.coefficients_sha256);
  j.Key("model").BeginObject().Key("plugin").Value(c.model_plugin).Key("options").BeginObject();
  for (const auto& o : c.model_options) j.Key(o.first).Value(o.second);
  j.EndObject().EndObject();
  j.Key("fit_status").Value(c.status.empty() ? std::string("unknown") : c.status);
  if (!c.tool.serial.empty()) j.Key("tool_serial").Value(c.tool.serial);
  j.Key("direction").Value(
      "raw to corrected: x = axes applied to the raw reading; u_i = sum_k poly[k][i] x_i^k; v = matrix u + bias "
      "(matrix row-major); G = v of gravity; F = A v of magnetic, A from alignment");
  j.Key("axes").BeginArray();
  for (const auto& e : c.axes.Entries()) j.Value(e);
  j.EndArray();
  j.Key("temperature").BeginObject().Key("order").Value(s.terms.temperature_order());
  j.Key("reference_c").ExactValue(s.terms.reference_c).Key("rule").Value("term(T) = sum_k term[k] (T - reference_c)^k");
  j.EndObject();
  if (s.gravity) {
    j.Key("gravity");
    TriadTerms(j, s, INCAL_TRIAD_GRAVITY, "the reference gravity's unit");
  }
  if (s.magnetic) {
    j.Key("magnetic");
    TriadTerms(j, s, INCAL_TRIAD_MAGNETIC, "nT");
    const uint32_t form = s.terms.by_power[0].alignment_form;
    j.Key("alignment").BeginObject().Key("form").Value(AlignmentName(form));
    j.Key("rule").Value("S = [[0, q4, -q5], [-q4, 0, q6], [q5, -q6, 0]]; A = I (none), I + S (small-angle), exp(S) (exact)");
    j.Key("q4_q5_q6_rad").BeginArray();
    for (const auto& nf : s.terms.by_power) {
      const double zero[3] = {0, 0, 0};
      Numbers(j, form == INCAL_ALIGNMENT_NONE ? zero : nf.alignment, 3);
    }
    j.EndArray().EndObject();
  }
  j.Key("declination_deg").ExactValue(c.reference.declination_deg);
  j.EndObject();
  return j.str() + "\n";
}

std::string ExportCsv(const ExportSource& s) {
  std::string out = ProvenanceLines(s, "csv", "# ");
  out += "name,value,sigma,unit,kind\n";
  char buf[64];
  for (const auto& p : s.coefficients.parameters) {
    std::snprintf(buf, sizeof buf, "%.17g", p.value);
    std::string row = CsvText(p.name) + "," + buf + ",";
    if (p.sigma) {
      std::snprintf(buf, sizeof buf, "%.17g", *p.sigma);
      row += buf;
    }
    out += row + "," + CsvText(p.unit) + "," + CsvText(p.kind) + "\n";
  }
  return out;
}

}  // namespace incal
