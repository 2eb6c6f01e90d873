// Batch rows: their record files, the summaries, fleet outliers and merging
// the rows of shards (docs/batch.md, "Outputs").
#include "jobs/batch_summary.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include "base/csv_text.h"
#include "base/errors.h"
#include "base/json_writer.h"
#include "base/number_text.h"
#include "geometry/statistics.h"
#include "incal/version.h"
#include "io/input_file.h"
#include "io/output_set.h"
#include "io/yaml_util.h"
#include "jobs/batch.h"

namespace incal {
namespace fs = std::filesystem;
namespace {

// Row files keep every bit (%.17g), so summaries made from them (resume,
// merge) equal the ones made in memory.
// (FormatG writes what printf would, faster; printf itself for the rest.)
std::string Printf(double v, int precision) {
  if (std::isfinite(v)) return FormatG(v, precision);
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", precision, v);
  return buf;
}
std::string Exact(double v) { return Printf(v, 17); }
std::string Print(std::optional<double> v) { return v ? Printf(*v, 12) : ""; }

struct Field {
  const char* name;
  std::optional<double> BatchRow::*member;
};
const Field kStatFields[] = {{"val_rms_inc", &BatchRow::val_rms_inc}, {"val_rms_tf", &BatchRow::val_rms_tf},
                             {"val_rms_azi", &BatchRow::val_rms_azi}, {"fit_rms_inc", &BatchRow::fit_rms_inc},
                             {"fit_rms_tf", &BatchRow::fit_rms_tf},   {"fit_rms_azi", &BatchRow::fit_rms_azi},
                             {"qc_gravity_max", &BatchRow::qc_gravity_max}, {"qc_field_max", &BatchRow::qc_field_max},
                             {"qc_dip_max", &BatchRow::qc_dip_max}};

std::vector<std::string> CoefficientColumns(const std::vector<BatchRow>& rows) {
  std::vector<std::string> names;
  for (const auto& r : rows)
    for (const auto& c : r.coefficients)
      if (std::find(names.begin(), names.end(), c.first) == names.end()) names.push_back(c.first);
  return names;
}

}  // namespace

std::string BatchRowYaml(const BatchRow& r, const std::string& manifest_sha) {
  // JSON, which yaml-cpp reads back.
  std::string s = "{\"index\": " + std::to_string(r.index) + ", \"total\": " + std::to_string(r.total) +
                  ", \"dataset\": " + JsonWriter::Quote(r.dataset) + ", \"name\": " + JsonWriter::Quote(r.name) +
                  ", \"serial\": " + JsonWriter::Quote(r.serial) + ", \"status\": " + JsonWriter::Quote(ToString(r.status)) +
                  ", \"reason\": " + JsonWriter::Quote(r.reason) + ", \"exit_code\": " + std::to_string(r.exit_code) +
                  ", \"fit_stations\": " + std::to_string(r.fit_stations) +
                  ", \"holdout_stations\": " + std::to_string(r.holdout_stations) +
                  ", \"qc_failed_stations\": " + std::to_string(r.qc_failed_stations) + ", \"time_ms\": " + Exact(r.time_ms) +
                  ", \"manifest_sha256\": " + JsonWriter::Quote(manifest_sha) +
                  ", \"base_sha256\": " + JsonWriter::Quote(r.base_sha256) +
                  ", \"config_sha256\": " + JsonWriter::Quote(r.config_sha256) +
                  ", \"data_sha256\": " + JsonWriter::Quote(r.data_sha256) +
                  ", \"plugins_sha256\": " + JsonWriter::Quote(r.plugins_sha256);
  if (!r.certificate.empty())
    s += ", \"certificate\": " + JsonWriter::Quote(r.certificate) +
         ", \"certificate_failed\": " + JsonWriter::Quote(r.certificate_failed);
  for (const Field& f : kStatFields)
    if (r.*f.member) s += ", \"" + std::string(f.name) + "\": " + Exact(*(r.*f.member));
  s += ", \"coefficients\": [";
  for (size_t i = 0; i < r.coefficients.size(); ++i)
    s += std::string(i ? ", " : "") + "[" + JsonWriter::Quote(r.coefficients[i].first) + ", " +
         Exact(r.coefficients[i].second) + ", " + (r.sigmas[i].second ? Exact(*r.sigmas[i].second) : "null") + "]";
  return s + "]}\n";
}

BatchRow BatchRowFromYaml(const std::string& text, const std::string& path, std::string* sha) {
  const YAML::Node n = YamlReader::Parse(text, path);
  return YamlReader::Guarded(path, [&] {
    BatchRow r;
    r.index = n["index"].as<size_t>();
    r.total = n["total"].as<size_t>();
    r.dataset = n["dataset"].as<std::string>();
    r.name = n["name"].as<std::string>();
    r.serial = n["serial"].as<std::string>();
    // A status this incal does not know vouches for nothing: fitted again.
    if (!FromString(n["status"].as<std::string>(), &r.status)) r.status = RunStatus::kError;
    r.reason = n["reason"].as<std::string>();
    r.exit_code = n["exit_code"].as<int>();
    r.fit_stations = n["fit_stations"].as<size_t>();
    r.holdout_stations = n["holdout_stations"].as<size_t>();
    r.qc_failed_stations = n["qc_failed_stations"].as<size_t>();
    r.time_ms = n["time_ms"].as<double>();
    if (sha) *sha = n["manifest_sha256"].as<std::string>();
    // Absent in records of incal before 0.3: then empty, which vouches for nothing.
    for (auto [key, member] : {std::pair{"base_sha256", &BatchRow::base_sha256}, {"config_sha256", &BatchRow::config_sha256},
                               {"data_sha256", &BatchRow::data_sha256}, {"plugins_sha256", &BatchRow::plugins_sha256}})
      if (n[key]) r.*member = n[key].as<std::string>();
    for (const Field& f : kStatFields)
      if (n[f.name]) r.*f.member = n[f.name].as<double>();
    if (n["certificate"]) r.certificate = n["certificate"].as<std::string>();
    if (n["certificate_failed"]) r.certificate_failed = n["certificate_failed"].as<std::string>();
    for (const auto& c : n["coefficients"]) {
      r.coefficients.emplace_back(c[0].as<std::string>(), c[1].as<double>());
      r.sigmas.emplace_back(c[0].as<std::string>(),
                            c[2].IsNull() ? std::nullopt : std::optional<double>(c[2].as<double>()));
    }
    return r;
  });
}

std::vector<FleetOutlier> FleetOutliers(const std::vector<BatchRow>& rows, double threshold) {
  std::vector<FleetOutlier> out;
  for (const std::string& name : CoefficientColumns(rows)) {
    std::vector<std::pair<const BatchRow*, double>> values;
    for (const auto& r : rows) {
      if (r.status != RunStatus::kConverged) continue;
      for (const auto& c : r.coefficients)
        if (c.first == name) values.emplace_back(&r, c.second);
    }
    if (values.size() < 5) continue;  // too few tools for a fleet median to mean anything
    std::vector<double> v, dev;
    for (const auto& x : values) v.push_back(x.second);
    const double median = Median(v);
    for (double x : v) dev.push_back(std::fabs(x - median));
    const double mad = Median(dev);
    if (!(mad > 0)) continue;
    for (const auto& x : values) {
      const double z = 0.6745 * (x.second - median) / mad;
      if (std::fabs(z) > threshold) out.push_back({name, x.first->dataset, x.first->serial, x.second, median, z});
    }
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const FleetOutlier& a, const FleetOutlier& b) { return std::fabs(a.robust_z) > std::fabs(b.robust_z); });
  return out;
}

// The certificate's columns only in batches with certificates.
bool AnyCertificate(const std::vector<BatchRow>& rows) {
  for (const auto& r : rows)
    if (!r.certificate.empty()) return true;
  return false;
}

std::string BatchSummaryCsv(const std::vector<BatchRow>& rows) {
  const std::vector<std::string> coefs = CoefficientColumns(rows);
  const bool certificates = AnyCertificate(rows);
  std::string s = "dataset,name,serial,status,exit_code,reason,fit_stations,holdout_stations";
  for (const Field& f : kStatFields) s += std::string(",") + f.name;
  s += ",qc_failed_stations,time_ms";
  if (certificates) s += ",certificate,certificate_failed";
  for (const auto& c : coefs) s += "," + CsvText(c);
  s += "\n";
  for (const auto& r : rows) {
    s += CsvText(r.dataset) + "," + CsvText(r.name) + "," + CsvText(r.serial) + "," + ToString(r.status) + "," +
         std::to_string(r.exit_code) + "," + CsvText(r.reason) + "," + std::to_string(r.fit_stations) + "," +
         std::to_string(r.holdout_stations);
    for (const Field& f : kStatFields) s += "," + Print(r.*f.member);
    s += "," + std::to_string(r.qc_failed_stations) + "," + Print(r.time_ms);
    if (certificates) s += "," + r.certificate + "," + CsvText(r.certificate_failed);
    for (const auto& name : coefs) {
      std::optional<double> v;
      for (const auto& c : r.coefficients)
        if (c.first == name) v = c.second;
      s += "," + Print(v);
    }
    s += "\n";
  }
  return s;
}

std::string BatchSummaryJson(const std::vector<BatchRow>& rows, double threshold) {
  JsonWriter j;
  size_t failed = 0;
  for (const auto& r : rows) failed += r.exit_code != 0;
  j.BeginObject().Key("incal_version").Value(INCAL_VERSION).Key("datasets").Value(rows.size());
  j.Key("failed").Value(failed).Key("rows").BeginArray();
  for (const auto& r : rows) {
    j.BeginObject().Key("dataset").Value(r.dataset).Key("name").Value(r.name).Key("serial").Value(r.serial);
    j.Key("status").Value(ToString(r.status)).Key("exit_code").Value(r.exit_code).Key("reason").Value(r.reason);
    j.Key("fit_stations").Value(r.fit_stations).Key("holdout_stations").Value(r.holdout_stations);
    for (const Field& f : kStatFields) j.Key(f.name).Value(r.*f.member);
    j.Key("qc_failed_stations").Value(r.qc_failed_stations).Key("time_ms").Value(r.time_ms);
    j.Key("resumed").Value(r.resumed).Key("refit_reason").Value(r.refit_reason);
    if (!r.certificate.empty())
      j.Key("certificate").Value(r.certificate).Key("certificate_failed").Value(r.certificate_failed);
    j.Key("coefficients").BeginObject();
    for (size_t i = 0; i < r.coefficients.size(); ++i)
      j.Key(r.coefficients[i].first).BeginObject().Key("value").Value(r.coefficients[i].second)
          .Key("sigma").Value(r.sigmas[i].second).EndObject();
    j.EndObject().EndObject();
  }
  j.EndArray();
  j.Key("outliers").BeginObject().Key("method").Value("robust z = 0.6745 (x - median) / MAD over converged tools (at least 5)");
  j.Key("threshold").Value(threshold).Key("tools").BeginArray();
  for (const auto& o : FleetOutliers(rows, threshold))
    j.BeginObject().Key("coefficient").Value(o.coefficient).Key("dataset").Value(o.dataset).Key("serial").Value(o.serial)
        .Key("value").Value(o.value).Key("fleet_median").Value(o.median).Key("robust_z").Value(o.robust_z).EndObject();
  j.EndArray().EndObject().EndObject();
  return j.str();
}

void WriteBatchSummary(const std::vector<BatchRow>& rows, const std::string& dir, const Shard& shard,
                       double threshold) {
  const std::string stem = shard.sharded() ? "summary.shard-" + std::to_string(shard.index) + "-of-" +
                                                 std::to_string(shard.count)
                                           : "summary";
  EnsureWritableFolder(dir);
  std::string outliers = "coefficient,dataset,serial,value,fleet_median,robust_z\n";
  for (const auto& o : FleetOutliers(rows, threshold))
    outliers += CsvText(o.coefficient) + "," + CsvText(o.dataset) + "," + CsvText(o.serial) + "," + Print(o.value) +
                "," + Print(o.median) + "," + Print(o.robust_z) + "\n";
  WriteFileAtomically(dir + "/" + stem + ".csv", BatchSummaryCsv(rows));
  WriteFileAtomically(dir + "/" + stem + ".json", BatchSummaryJson(rows, threshold));
  if (!shard.sharded()) WriteFileAtomically(dir + "/outliers.csv", outliers);
}

std::vector<BatchRow> MergeBatchRows(const std::vector<std::string>& dirs) {
  std::map<size_t, BatchRow> by_index;
  size_t total = 0;
  for (const auto& dir : dirs) {
    const fs::path rows_dir = fs::path(dir) / ".incal-batch" / "rows";
    if (!fs::is_directory(rows_dir))
      throw UsageError("incal batch --merge: " + dir + " holds no batch records (" + rows_dir.string() + ")");
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(rows_dir))
      if (e.path().extension() == ".json") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      BatchRow r = BatchRowFromYaml(ReadInputFile(f.string(), 16ull << 20, "a batch record", true), f.string(), nullptr);
      if (total && r.total != total)
        throw UsageError("incal batch --merge: " + f.string() + " belongs to a batch of " + std::to_string(r.total) +
                         " datasets, the others to one of " + std::to_string(total));
      total = r.total;
      if (r.base_sha256.empty())
        throw UsageError("incal batch --merge: " + f.string() + " was made by an incal that did not record its base "
                         "config, so the shards cannot be shown to share one; run that shard again");
      if (!by_index.empty() && by_index.begin()->second.base_sha256 != r.base_sha256)
        throw UsageError("incal batch --merge: " + f.string() + " was made with another base config than " +
                         by_index.begin()->second.dataset + "'s record (SHA-256 " + r.base_sha256.substr(0, 12) +
                         " against " + by_index.begin()->second.base_sha256.substr(0, 12) +
                         "); shards of one batch share its config");
      auto [it, fresh] = by_index.emplace(r.index, r);
      if (!fresh && it->second.dataset != r.dataset)
        throw UsageError("incal batch --merge: two records for dataset number " + std::to_string(r.index) + ": " +
                         it->second.dataset + " and " + r.dataset);
    }
  }
  std::string missing;
  size_t n_missing = 0;
  for (size_t i = 0; i < total; ++i)
    if (!by_index.count(i) && ++n_missing <= 5) missing += (missing.empty() ? "" : ", ") + std::to_string(i);
  if (n_missing || by_index.empty())
    throw UsageError("incal batch --merge: " + std::to_string(n_missing) + " of " + std::to_string(total) +
                     " datasets have no record in the given folders (numbers " + missing +
                     (n_missing > 5 ? ", ..." : "") + "); run their shards first");
  std::vector<BatchRow> rows;
  for (auto& kv : by_index) rows.push_back(std::move(kv.second));
  return rows;
}

}  // namespace incal
