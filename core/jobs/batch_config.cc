// Reading a batch config and its dataset list: a glob, a list, or a manifest
// CSV whose columns override config keys per dataset (docs/batch.md).
#include "jobs/batch_config.h"

#include <glob.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>

#include "base/csv_text.h"
#include "base/errors.h"
#include "io/input_file.h"
#include "io/paths.h"
#include "io/yaml_util.h"
#include "jobs/batch.h"

namespace incal {
namespace fs = std::filesystem;
namespace {

// Manifest columns with a short name, and the config key each sets.
const std::map<std::string, std::string>& ManifestKeys() {
  static const std::map<std::string, std::string> k = {{"gravity", "reference.gravity"},
                                                       {"field_nT", "reference.field_nT"},
                                                       {"dip_deg", "reference.dip_deg"},
                                                       {"declination_deg", "reference.declination_deg"},
                                                       {"serial", "tool.serial"}};
  return k;
}

std::vector<BatchDataset> FromManifest(const std::string& path) {
  const std::string content = ReadInputFile(path, 64ull << 20, "the batch manifest", false);
  TextLines lines(content);
  std::string text;
  std::vector<std::string> header;
  std::vector<BatchDataset> out;
  size_t line_no = 0;
  long path_col = -1, serial_col = -1;
  std::vector<std::string> keys;  // per column: the config key it sets ("" for path)
  while (lines.Next(&text)) {
    ++line_no;
    if (line_no == 1 && text.compare(0, 3, "\xEF\xBB\xBF") == 0) text = text.substr(3);  // a UTF-8 BOM, as in datasets
    const std::string where = path + ":" + std::to_string(line_no);
    if (header.empty()) RefuseCrLineEndings(text, where);
    if (IsSkippedCsvLine(text)) continue;
    std::vector<std::string> f = SplitCsvFields(text, where);
    if (header.empty()) {
      header = f;
      std::map<std::string, std::string> key_column;  // config key -> the column that sets it
      for (size_t i = 0; i < header.size(); ++i) {
        const std::string& h = header[i];
        const std::string key = h == "path" ? "path" : ManifestKeys().count(h) ? ManifestKeys().at(h) : h;
        auto [it, fresh] = key_column.emplace(key, h);
        if (!fresh)
          throw ConfigError(where + ": columns '" + it->second + "' and '" + h + "' both set " + key +
                            (it->second == h ? " (a duplicated column)" : "") + "; keep one");
        if (h == "path") {
          path_col = static_cast<long>(i);
          keys.push_back("");
        } else if (ManifestKeys().count(h)) {
          if (h == "serial") serial_col = static_cast<long>(i);
          keys.push_back(ManifestKeys().at(h));
        } else if (h.find('.') != std::string::npos && h.rfind("dataset.", 0) != 0 && h.rfind("output.", 0) != 0) {
          keys.push_back(h);  // any config key by its path, e.g. model.plugin
        } else {
          throw ConfigError(where + ": column '" + h + "': expected path, serial, gravity, field_nT, dip_deg, "
                            "declination_deg or a config key such as model.plugin (not dataset.* or output.*)");
        }
      }
      if (path_col < 0) throw ConfigError(where + ": the manifest has no 'path' column");
      continue;
    }
    if (f.size() != header.size())
      throw ConfigError(where + ": " + std::to_string(f.size()) + " fields; expected " +
                        std::to_string(header.size()) + " as in the header");
    BatchDataset d;
    if (f[path_col].empty()) throw ConfigError(where + ": empty path");
    d.path = ResolveRelativeTo(path, f[path_col]);
    if (serial_col >= 0) d.serial = f[serial_col];
    for (size_t i = 0; i < f.size(); ++i)
      if (!keys[i].empty() && !f[i].empty()) d.overrides.push_back(keys[i] + "=" + f[i]);
    out.push_back(std::move(d));
  }
  if (out.empty()) throw ConfigError(path + ": the manifest lists no datasets");
  return out;
}

std::vector<BatchDataset> FromGlob(const YamlReader& r, const std::string& config, const std::string& pattern) {
  const std::string full = ResolveRelativeTo(config, pattern);
  glob_t g{};
  const int rc = ::glob(full.c_str(), 0, nullptr, &g);
  std::vector<BatchDataset> out;
  if (rc == 0)
    for (size_t i = 0; i < g.gl_pathc; ++i) out.push_back({g.gl_pathv[i], "", {}, ""});
  globfree(&g);
  if (out.empty()) r.Fail("datasets.glob", "'" + full + "' matches no files");
  return out;
}

BatchConfig ReadBatchConfig(const YAML::Node& root, const std::string& path,
                            const std::vector<std::string>& overrides) {
  YamlReader r(path, overrides);
  r.CheckKeys(root, "", {"base", "datasets", "output", "outliers"});
  BatchConfig c;
  c.path = path;
  if (!root["base"]) r.Fail("base", "missing; expected the fit config every dataset is fitted with");
  c.base_path = ResolveRelativeTo(path, r.String(root["base"], "base"));
  LoadFitConfig(c.base_path);  // errors in the base are found before any dataset is fitted
  const YAML::Node d = root["datasets"];
  if (!d) r.Fail("datasets", "missing; expected {glob: PATTERN}, {list: [...]} or {manifest: CSV}");
  r.CheckKeys(d, "datasets", {"glob", "list", "manifest"});
  if (d.size() != 1) r.Fail("datasets", "expected exactly one of glob, list or manifest");
  if (d["glob"]) c.datasets = FromGlob(r, path, r.String(d["glob"], "datasets.glob"));
  if (d["list"])
    for (const auto& p : r.StringList(d["list"], "datasets.list")) c.datasets.push_back({ResolveRelativeTo(path, p), "", {}, ""});
  if (d["manifest"]) c.datasets = FromManifest(ResolveRelativeTo(path, r.String(d["manifest"], "datasets.manifest")));
  if (c.datasets.empty()) r.Fail("datasets", "no datasets");
  std::stable_sort(c.datasets.begin(), c.datasets.end(),
                   [](const BatchDataset& a, const BatchDataset& b) { return a.path < b.path; });
  std::map<std::string, std::string> names;
  for (auto& ds : c.datasets) {
    ds.name = fs::path(ds.path).stem().string();
    // "..csv" would write into output.dir itself, "...csv" into its parent;
    // names with a leading dot are incal's own (.incal-batch).
    if (ds.name.empty() || ds.name[0] == '.')
      throw ConfigError(path + ": dataset '" + ds.path + "': its output folder would be named '" + ds.name +
                        "'; a dataset's file name must not begin with a dot (rename it)");
    auto [it, fresh] = names.emplace(ds.name, ds.path);
    if (!fresh)
      throw ConfigError(path + ": datasets '" + it->second + "' and '" + ds.path + "' would both write to the folder '" +
                        ds.name + "'; rename one");
  }
  c.output_dir = ResolveRelativeTo(path, "out/batch");
  if (root["output"]) {
    r.CheckKeys(root["output"], "output", {"dir"});
    if (root["output"]["dir"]) c.output_dir = ResolveRelativeTo(path, r.String(root["output"]["dir"], "output.dir"));
  }
  if (root["outliers"]) {
    r.CheckKeys(root["outliers"], "outliers", {"threshold"});
    if (root["outliers"]["threshold"])
      c.outlier_threshold = r.Double(root["outliers"]["threshold"], "outliers.threshold", 0.5, 1e6);
  }
  return c;
}

long ParseCount(const std::string& text, const std::string& what, long min) {
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || v < min || v > 1000000)
    throw UsageError(what + ": '" + text + "': expected a whole number >= " + std::to_string(min));
  return v;
}

}  // namespace

BatchConfig LoadBatchConfig(const std::string& path, const std::vector<std::string>& overrides) {
  YAML::Node root = YamlReader::LoadFile(path);
  YamlReader::ApplyOverrides(root, overrides);
  return YamlReader::Guarded(path, [&] { return ReadBatchConfig(root, path, overrides); });
}

Shard ResolveShard(const std::string& option, const std::string& count_option) {
  Shard s;
  if (!option.empty()) {
    const size_t slash = option.find('/');
    if (slash == std::string::npos) throw UsageError("--shard " + option + ": expected K/N, e.g. --shard 0/4");
    s.index = ParseCount(option.substr(0, slash), "--shard " + option, 0);
    s.count = ParseCount(option.substr(slash + 1), "--shard " + option, 1);
  } else if (const char* id = std::getenv("SLURM_ARRAY_TASK_ID")) {
    const char* n = std::getenv("SLURM_ARRAY_TASK_COUNT");
    if (!n) throw UsageError("SLURM_ARRAY_TASK_ID is set but SLURM_ARRAY_TASK_COUNT is not");
    // The array may start anywhere (--array=1-N): shards count from its first task.
    const char* min = std::getenv("SLURM_ARRAY_TASK_MIN");
    s.index = ParseCount(id, "SLURM_ARRAY_TASK_ID", 0) - (min ? ParseCount(min, "SLURM_ARRAY_TASK_MIN", 0) : 0);
    s.count = ParseCount(n, "SLURM_ARRAY_TASK_COUNT", 1);
  } else if (const char* k = std::getenv("JOB_COMPLETION_INDEX")) {
    if (count_option.empty())
      throw UsageError("JOB_COMPLETION_INDEX is set: give the job's completions with --shard-count N");
    s.index = ParseCount(k, "JOB_COMPLETION_INDEX", 0);
    s.count = ParseCount(count_option, "--shard-count", 1);
  } else if (!count_option.empty()) {
    throw UsageError("--shard-count is for Kubernetes indexed jobs (JOB_COMPLETION_INDEX), which is not set");
  }
  if (s.index < 0 || s.index >= s.count)
    throw UsageError("shard " + std::to_string(s.index) + " of " + std::to_string(s.count) + ": expected 0 to " +
                     std::to_string(s.count - 1));
  return s;
}

}  // namespace incal
