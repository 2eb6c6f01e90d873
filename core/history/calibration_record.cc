#include "history/calibration_record.h"

#include <sys/stat.h>

#include <cstdint>
#include <cstdio>
#include <ctime>
#include <filesystem>

#include "base/errors.h"
#include "base/json_reader.h"
#include "base/sha256.h"
#include "io/input_file.h"
#include "io/output_set.h"
#include "outputs/coefficients_file.h"

namespace incal {

namespace {

std::string Utc(std::time_t t) {
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::optional<double> Number(const JsonValue* v) { return v ? v->Number() : std::nullopt; }
std::string Text(const JsonValue* v) { return v ? v->Text() : ""; }

// The validation figures: held-out stations when there are any, else the fit's.
void ReadAngles(const JsonValue& report, CalibrationRecord* r) {
  const JsonValue* after = report.At({"angles", "after"});
  if (!after) return;
  const std::optional<double> n_holdout = Number(after->At({"holdout", "inc", "n"}));
  const bool holdout = n_holdout && *n_holdout > 0;
  const JsonValue* a = after->Find(holdout ? "holdout" : "fit");
  r->validation_split = holdout ? "holdout" : "fit";
  if (!a) return;
  r->dev_rms = Number(a->At({"inc", "rms"}));
  r->rb_rms = Number(a->At({"tf", "rms"}));
  r->azim_rms = Number(a->At({"azi", "rms"}));
  r->dev_max = Number(a->At({"inc", "max_abs"}));
  r->rb_max = Number(a->At({"tf", "max_abs"}));
  r->azim_max = Number(a->At({"azi", "max_abs"}));
}

void ReadReport(const std::string& path, CalibrationRecord* r) {
  const JsonValue report = ParseJson(ReadInputFile(path, UINT64_MAX, "a fit's report", true), path);
  r->status = Text(report.Find("status"));
  r->incal_version = Text(report.Find("incal_version"));
  r->model = Text(report.Find("model"));
  r->solver = Text(report.Find("solver"));
  r->objective = Text(report.Find("objective"));
  ReadAngles(report, r);
  r->qc_gravity_rms = Number(report.At({"qc", "gravity_total", "rms"}));
  r->qc_field_rms_nT = Number(report.At({"qc", "field_total", "rms"}));
  r->qc_dip_rms_deg = Number(report.At({"qc", "dip", "rms"}));
}

}  // namespace

std::string UtcNow() { return Utc(std::time(nullptr)); }

const RecordedCoefficient* FindCoefficient(const CalibrationRecord& c, const std::string& name, size_t hint) {
  if (hint < c.coefficients.size() && c.coefficients[hint].name == name) return &c.coefficients[hint];
  for (const auto& k : c.coefficients)
    if (k.name == name) return &k;
  return nullptr;
}

std::string CalibratedAt(const std::string& tool_date, const std::string& dir) {
  if (!tool_date.empty()) return tool_date;
  struct stat st{};
  return ::stat((std::filesystem::path(dir) / kManifestName).c_str(), &st) == 0 ? Utc(st.st_mtime) : UtcNow();
}

std::optional<std::time_t> ParseUtc(const std::string& iso) {
  std::tm tm{};
  int y, mo, d, h = 0, mi = 0, s = 0;
  if (std::sscanf(iso.c_str(), "%d-%d-%dT%d:%d:%d", &y, &mo, &d, &h, &mi, &s) < 3) return std::nullopt;
  tm.tm_year = y - 1900;
  tm.tm_mon = mo - 1;
  tm.tm_mday = d;
  tm.tm_hour = h;
  tm.tm_min = mi;
  tm.tm_sec = s;
  return timegm(&tm);
}

CalibrationRecord ReadCalibrationRecord(const std::string& dir) {
  namespace fs = std::filesystem;
  const fs::path d = fs::absolute(dir).lexically_normal();
  std::string why;
  if (!fs::is_directory(d)) throw ConfigError(dir + ": not a folder");
  if (!fs::exists(d / kManifestName))
    throw ConfigError(dir + ": no " + std::string(kManifestName) + "; not an incal output folder");
  if (!VerifyOutputSet(d.string(), &why)) throw ConfigError(dir + ": not a complete output set: " + why);
  if (!fs::exists(d / "coefficients.yaml") || !fs::exists(d / "report.json"))
    throw ConfigError(dir + ": not a fit's output set (coefficients.yaml and report.json expected)");
  CalibrationRecord r;
  r.output_dir = d.string();
  r.manifest_sha256 = Sha256Hex(ReadInputFile((d / kManifestName).string(), kMaxConfigBytes, "the manifest", true));
  const CoefficientsFile c = CoefficientsFile::Read((d / "coefficients.yaml").string());
  r.serial = c.tool.serial;
  r.tool_type = c.tool.type;
  r.operator_name = c.tool.operator_name;
  r.stand = c.tool.stand;
  r.calibrated_at = CalibratedAt(c.tool.date, d.string());
  r.recorded_at = UtcNow();
  for (const auto& p : c.parameters) r.coefficients.push_back({p.name, p.value, p.sigma, p.unit, p.kind});
  if (c.reference.has_gravity) r.reference_gravity = c.reference.gravity;
  if (c.reference.has_field) r.reference_field_nT = c.reference.field_nT;
  ReadReport((d / "report.json").string(), &r);
  if (fs::exists(d / "certificate.json")) {
    const std::string path = (d / "certificate.json").string();
    r.certificate = Text(ParseJson(ReadInputFile(path, kMaxConfigBytes, "certificate.json", true), path).Find("verdict"));
  }
  return r;
}

}  // namespace incal
