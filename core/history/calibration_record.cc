#include "history/calibration_record.h"

#include <sys/stat.h>

#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "base/errors.h"
#include "base/sha256.h"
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

std::string Bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::optional<double> Number(const YAML::Node& n) {
  if (!n || !n.IsScalar() || n.Scalar() == "null") return std::nullopt;
  return n.as<double>();
}

std::string Text(const YAML::Node& n) { return n && n.IsScalar() ? n.Scalar() : ""; }

// The validation figures: held-out stations when there are any, else the fit's.
void ReadAngles(const YAML::Node& report, CalibrationRecord* r) {
  const YAML::Node after = report["angles"]["after"];
  if (!after) return;
  const bool holdout = after["holdout"] && after["holdout"]["inc"] && after["holdout"]["inc"]["n"] &&
                       after["holdout"]["inc"]["n"].as<long>() > 0;
  const YAML::Node a = after[holdout ? "holdout" : "fit"];
  r->validation_split = holdout ? "holdout" : "fit";
  if (!a) return;
  r->dev_rms = Number(a["inc"]["rms"]);
  r->rb_rms = Number(a["tf"]["rms"]);
  r->azim_rms = Number(a["azi"]["rms"]);
  r->dev_max = Number(a["inc"]["max_abs"]);
  r->rb_max = Number(a["tf"]["max_abs"]);
  r->azim_max = Number(a["azi"]["max_abs"]);
}

void ReadReport(const std::string& path, CalibrationRecord* r) {
  YAML::Node report;
  try {
    report = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ": cannot be read as JSON: " + e.what());
  }
  r->status = Text(report["status"]);
  r->incal_version = Text(report["incal_version"]);
  r->model = Text(report["model"]);
  r->solver = Text(report["solver"]);
  r->objective = Text(report["objective"]);
  ReadAngles(report, r);
  const YAML::Node qc = report["qc"];
  if (qc) {
    r->qc_gravity_rms = Number(qc["gravity_total"]["rms"]);
    r->qc_field_rms_nT = Number(qc["field_total"]["rms"]);
    r->qc_dip_rms_deg = Number(qc["dip"]["rms"]);
  }
}

}  // namespace

std::string UtcNow() { return Utc(std::time(nullptr)); }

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
  r.manifest_sha256 = Sha256Hex(Bytes((d / kManifestName).string()));
  const CoefficientsFile c = CoefficientsFile::Read((d / "coefficients.yaml").string());
  r.serial = c.tool.serial;
  r.tool_type = c.tool.type;
  r.operator_name = c.tool.operator_name;
  r.stand = c.tool.stand;
  struct stat st{};
  r.calibrated_at = !c.tool.date.empty() ? c.tool.date
                    : ::stat((d / kManifestName).c_str(), &st) == 0 ? Utc(st.st_mtime)
                                                                     : UtcNow();
  r.recorded_at = UtcNow();
  for (const auto& p : c.parameters) r.coefficients.push_back({p.name, p.value, p.sigma, p.unit, p.kind});
  if (c.reference.has_gravity) r.reference_gravity = c.reference.gravity;
  if (c.reference.has_field) r.reference_field_nT = c.reference.field_nT;
  ReadReport((d / "report.json").string(), &r);
  if (fs::exists(d / "certificate.json")) {
    try {
      r.certificate = Text(YAML::LoadFile((d / "certificate.json").string())["verdict"]);
    } catch (const YAML::Exception& e) {
      throw ConfigError((d / "certificate.json").string() + ": cannot be read: " + e.what());
    }
  }
  return r;
}

}  // namespace incal
