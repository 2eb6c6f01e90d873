// Running a batch: a pool of threads over the shard's datasets, each fitted
// and written exactly as `incal fit` would, each recorded in a row file once
// its outputs are complete (docs/batch.md, "Resuming").
#include "jobs/batch.h"

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>

#include "base/errors.h"
#include "base/parallel_for.h"
#include "base/sha256.h"
#include "certificate/certificate.h"
#include "certificate/certificate_json.h"
#include "fit/fit.h"
#include "fit/fit_config.h"
#include "history/history_db.h"
#include "history/history_recorder.h"
#include "history/record_of_fit.h"
#include "incal/version.h"
#include "io/deferred_sync.h"
#include "io/input_file.h"
#include "io/output_set.h"
#include "io/paths.h"
#include "io/yaml_util.h"
#include "jobs/coverage.h"
#include "outputs/fit_outputs.h"
#include "plugin_host/plugin_registry.h"

namespace incal {
namespace fs = std::filesystem;
namespace {

std::optional<double> Rms(const SummaryStats& s) { return s.n ? std::optional<double>(s.rms) : std::nullopt; }

BatchRow RowFromFit(const FitResult& r) {
  BatchRow row;
  row.status = StatusOf(r.status);
  row.reason = r.status_message;
  row.exit_code = r.ExitCode();
  row.fit_stations = r.prepared.fit_stations;
  row.holdout_stations = r.prepared.holdout_stations;
  if (r.prepared.holdout_stations) {
    row.val_rms_inc = Rms(r.evaluation.after_holdout.inc);
    row.val_rms_tf = Rms(r.evaluation.after_holdout.tf);
    row.val_rms_azi = Rms(r.evaluation.after_holdout.azi);
  }
  row.fit_rms_inc = Rms(r.evaluation.after_fit.inc);
  row.fit_rms_tf = Rms(r.evaluation.after_fit.tf);
  row.fit_rms_azi = Rms(r.evaluation.after_fit.azi);
  if (r.evaluation.qc_after.gravity_total.n) row.qc_gravity_max = r.evaluation.qc_after.gravity_total.max_abs;
  if (r.evaluation.after.magnetic && r.evaluation.qc_after.field_total.n)
    row.qc_field_max = r.evaluation.qc_after.field_total.max_abs;
  if (r.evaluation.after.magnetic && r.evaluation.qc_after.dip.n) row.qc_dip_max = r.evaluation.qc_after.dip.max_abs;
  const CoverageLimits qc;
  for (size_t s = 0; s < r.data->size(); ++s) row.qc_failed_stations += !PassesFieldQc(r, s, qc);
  row.time_ms = r.time_total_ms;
  for (const auto& c : r.coefficients) {
    row.coefficients.emplace_back(c.name, c.value);
    row.sigmas.emplace_back(c.name, c.sigma);
  }
  return row;
}

std::string ReadSmall(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The row of a dataset whose outputs a previous run completed from the
// same inputs, or nothing; *why says why a recorded set is fitted again.
std::optional<BatchRow> Resumable(const std::string& out_dir, const std::string& row_path, const BatchRow& inputs,
                                  std::string* why) {
  if (!fs::exists(row_path)) return std::nullopt;
  std::string broken;
  if (!VerifyOutputSet(out_dir, &broken)) {
    *why = "its outputs are not a complete set (" + broken + ")";
    return std::nullopt;
  }
  try {
    std::string sha;
    BatchRow row = BatchRowFromYaml(ReadSmall(row_path), row_path, &sha);
    if (row.status == RunStatus::kError) return std::nullopt;  // always fitted again
    if (sha != Sha256Hex(ReadSmall(out_dir + "/incal-manifest.json")))
      *why = "its outputs are not the set its record vouches for";
    else if (row.config_sha256.empty())
      *why = "its record was made by an incal that did not record its inputs";
    else if (row.data_sha256 != inputs.data_sha256)
      *why = "the dataset changed since its outputs were written";
    else if (row.config_sha256 != inputs.config_sha256)
      *why = "the base config or the dataset's manifest settings changed";
    else if (row.plugins_sha256 != inputs.plugins_sha256)
      *why = "the model or solver plugin, or incal, changed";
    if (!why->empty()) return std::nullopt;
    row.resumed = true;
    return row;
  } catch (const Error&) {
    *why = "its record cannot be read";
    return std::nullopt;
  }
}

// The SHA-256 of each plugin library a batch uses, hashed once.
class PluginHashes {
 public:
  explicit PluginHashes(const PluginRegistry& plugins) : plugins_(plugins) {}
  // incal's version and the model's and solver's libraries; an error (an
  // unknown plugin) is left for the fit to report, and hashes as such.
  std::string Of(const FitConfig& c) {
    std::string text = std::string(INCAL_VERSION) + "\n";
    for (auto [kind, name] : {std::pair{INCAL_PLUGIN_MODEL, c.model.plugin}, {INCAL_PLUGIN_SOLVER, c.solver.plugin}}) {
      std::lock_guard<std::mutex> lock(mutex_);
      std::string& hash = by_name_[std::to_string(kind) + ":" + name];
      if (hash.empty()) {
        try {
          hash = Sha256Hex(ReadInputFile(plugins_.Find(kind, name).path, UINT64_MAX, "a plugin library", true));
        } catch (const Error& e) {
          hash = std::string("unavailable: ") + e.what();
        }
      }
      text += name + " " + hash + "\n";
    }
    return Sha256Hex(text);
  }

 private:
  const PluginRegistry& plugins_;
  std::mutex mutex_;
  std::map<std::string, std::string> by_name_;
};

// What dataset `ds` is fitted from, as BatchRow's hashes.
BatchRow InputsOf(const BatchDataset& ds, const FitConfig& config, const std::string& base_text,
                  PluginHashes* plugins) {
  BatchRow in;
  in.base_sha256 = Sha256Hex(base_text);
  std::string text = base_text;
  for (const auto& o : ds.overrides) text += "\n--set " + o;
  in.config_sha256 = Sha256Hex(text);
  try {
    in.data_sha256 = Sha256Hex(ReadInputFile(ds.path, config.dataset.max_bytes, "the dataset", true));
  } catch (const Error& e) {
    in.data_sha256 = "unreadable";  // the fit says why
  }
  in.plugins_sha256 = plugins->Of(config);
  return in;
}

// A worker's fit configs: the base with a dataset's overrides is read once
// for a run of datasets with the same overrides (a glob's datasets all have
// none), and only dataset.path is set per dataset, as FitConfigForDataset
// sets it. Reading the YAML for each dataset cost more than a tenth of a
// small fit. One entry: a manifest whose rows all differ gains nothing.
class DatasetConfigs {
 public:
  DatasetConfigs(YAML::Node base, std::string base_path) : base_(std::move(base)), base_path_(std::move(base_path)) {}
  FitConfig For(const BatchDataset& ds) {
    if (last_ && last_overrides_ == ds.overrides) {
      FitConfig c = *last_;
      c.dataset.path = AbsoluteNormalPath(ds.path);
      return c;
    }
    last_.reset();
    FitConfig c = FitConfigForDataset(base_, base_path_, ds.overrides, ds.path);
    last_ = c;
    last_overrides_ = ds.overrides;
    return c;
  }

 private:
  YAML::Node base_;
  std::string base_path_;
  std::optional<FitConfig> last_;
  std::vector<std::string> last_overrides_;
};

// What every dataset's work shares.
struct BatchContext {
  const BatchConfig& config;
  const PluginRegistry& plugins;
  const BatchOptions& options;
  const std::string& base_text;
  std::string rows_dir;
  Durability durability;
  PluginHashes* plugin_hashes;
  HistoryRecorder* history;  // the history databases, kept open for the run
};

std::vector<size_t> DatasetsOfShard(const BatchConfig& config, const Shard& shard) {
  std::vector<size_t> mine;
  for (size_t i = 0; i < config.datasets.size(); ++i)
    if (static_cast<long>(i % shard.count) == shard.index) mine.push_back(i);
  return mine;
}

// A dataset fitted and its outputs written, as a row; a failure is the
// row's status, reason and exit code (*manifest_sha256 stays empty).
// Without a config (its reading failed), it is read again inside the
// guard, so that its error becomes the row's.
BatchRow FitDataset(const BatchContext& ctx, const BatchDataset& ds, const std::optional<FitConfig>& fit_config,
                    DatasetConfigs* configs, const std::string& out_dir, std::string* manifest_sha256,
                    std::optional<CalibrationRecord>* record) {
  BatchRow row;
  try {
    const FitResult r = Fit(fit_config ? *fit_config : configs->For(ds), ctx.plugins);
    std::optional<Certificate> certificate;
    std::vector<OutputFile> extra;
    if (r.config.certificate.enabled) {
      certificate = Certify(r, ToCoefficientsFile(r).ToYaml(), ctx.plugins);
      extra = CertificateFiles(*certificate, r);
    }
    *manifest_sha256 = WriteFitOutputs(r, out_dir, ctx.durability, 1, std::move(extra));
    row = RowFromFit(r);
    if (certificate) {
      row.certificate = certificate->pass() ? "pass" : "fail";
      row.certificate_failed = FailedNames(*certificate);
      row.exit_code = CertificateExitCode(r, *certificate);
    }
    if (record) *record = RecordOfFit(r, row.certificate, *manifest_sha256, out_dir);
  } catch (const Error& e) {
    row.status = RunStatus::kError;
    row.reason = e.what();
    row.exit_code = e.code();
  } catch (const std::bad_alloc&) {
    row.status = RunStatus::kError;
    row.reason = ds.path + ": out of memory";
    row.exit_code = kExitInternal;
  } catch (const std::exception& e) {  // a bug; the other datasets go on
    row.status = RunStatus::kError;
    row.reason = ds.path + ": internal error (please report it): " + e.what();
    row.exit_code = kExitInternal;
  }
  return row;
}

// The row's record, written after the outputs: a record vouches for a
// complete set. One that cannot be written makes the row an output error.
void RecordRow(const BatchContext& ctx, const std::string& row_path, const std::string& manifest_sha256,
               BatchRow* row) {
  try {
    WriteFileAtomically(row_path, BatchRowYaml(*row, row->status == RunStatus::kError ? "" : manifest_sha256),
                        ctx.durability);
  } catch (const Error& e) {
    row->status = RunStatus::kError;
    row->reason = std::string("the outputs were written but not its batch record (it is fitted again on "
                              "resume): ") + e.what();
    row->exit_code = kExitOutput;
  }
}

// Dataset i: resumed from its record when that still vouches for its
// outputs, else fitted, written and recorded.
BatchRow ProcessDataset(const BatchContext& ctx, size_t i, DatasetConfigs* configs) {
  const BatchDataset& ds = ctx.config.datasets[i];
  const std::string out_dir = ctx.config.output_dir + "/" + ds.name;
  const std::string row_path = ctx.rows_dir + "/" + ds.name + ".json";
  BatchRow inputs;
  std::optional<FitConfig> fit_config;
  try {
    fit_config = configs->For(ds);
    inputs = InputsOf(ds, *fit_config, ctx.base_text, ctx.plugin_hashes);
  } catch (const Error&) {
    // a config error of this dataset (a manifest value): the fit below reports it
  }
  std::string refit_reason;
  std::optional<BatchRow> resumed =
      ctx.options.force || !fit_config ? std::nullopt : Resumable(out_dir, row_path, inputs, &refit_reason);
  // A complete set is recorded in the history whether fitted now or before
  // (once: by its manifest hash).
  const std::string db = !ctx.options.record_db.empty() ? ctx.options.record_db
                         : fit_config                    ? fit_config->history_db
                                                         : std::string();
  if (resumed) {
    if (!db.empty()) ctx.history->Record(db, out_dir, inputs.config_sha256, inputs.data_sha256);
    return std::move(*resumed);
  }
  std::string manifest_sha256;  // of the set written, which the row vouches for
  std::optional<CalibrationRecord> record;  // made in memory: reading the set back cost more than the fit
  BatchRow fresh = FitDataset(ctx, ds, fit_config, configs, out_dir, &manifest_sha256, db.empty() ? nullptr : &record);
  if (record) {
    record->config_sha256 = inputs.config_sha256;
    record->data_sha256 = inputs.data_sha256;
    ctx.history->Submit(db, std::move(*record));
  }
  fresh.index = i;
  fresh.total = ctx.config.datasets.size();
  fresh.dataset = ds.path;
  fresh.name = ds.name;
  fresh.serial = ds.serial;
  fresh.base_sha256 = inputs.base_sha256;
  fresh.config_sha256 = inputs.config_sha256;
  fresh.data_sha256 = inputs.data_sha256;
  fresh.plugins_sha256 = inputs.plugins_sha256;
  RecordRow(ctx, row_path, manifest_sha256, &fresh);
  fresh.refit_reason = std::move(refit_reason);
  return fresh;
}

}  // namespace

int BatchRun::ExitCode() const {
  if (interrupted) return 130;
  return failed ? 1 : 0;
}

BatchRun RunBatch(const BatchConfig& config, const PluginRegistry& plugins, const BatchOptions& options) {
  if (!options.record_db.empty()) HistoryDb(options.record_db, HistoryDb::Mode::kWrite);  // its errors before any fit
  const std::vector<size_t> mine = DatasetsOfShard(config, options.shard);
  const std::string rows_dir = config.output_dir + "/.incal-batch/rows";
  EnsureWritableFolder(config.output_dir);  // before any fit: a folder incal cannot write is exit 6 at once
  EnsureWritableFolder(rows_dir);

  const std::string base_text = ReadInputFile(config.base_path, kMaxConfigBytes, "the YAML file", true);
  const YAML::Node base = YamlReader::Parse(base_text, config.base_path);  // parsed once, copied per dataset
  PluginHashes plugin_hashes(plugins);
  // Per-set fsyncs cost more than a small fit; one syncfs at the end makes
  // the batch durable, and a set torn by a power failure before it fails
  // verification on resume and is fitted again (docs/batch.md).
  const Durability durability = options.durable ? Durability::kSyncEach : Durability::kDeferred;
  std::unique_ptr<DeferredSync> sync;
  if (!options.durable) sync = std::make_unique<DeferredSync>(config.output_dir);
  HistoryRecorder history;
  const BatchContext ctx{config, plugins, options, base_text, rows_dir, durability, &plugin_hashes, &history};
  std::vector<std::optional<BatchRow>> rows(mine.size());
  // Each thread reads its own copy of the base: yaml-cpp nodes are not safe to share.
  std::vector<DatasetConfigs> configs;
  for (int t = 0; t < ParallelThreads(options.jobs, mine.size()); ++t)
    configs.emplace_back(YAML::Clone(base), config.base_path);
  std::mutex mutex;
  BatchProgress progress;
  progress.total = mine.size();
  const auto t0 = std::chrono::steady_clock::now();
  ParallelFor(options.jobs, mine.size(), [&](size_t k, int worker) {
    if (options.stop && options.stop->load()) return;  // this dataset stays undone
    BatchRow row = ProcessDataset(ctx, mine[k], &configs[worker]);
    if (sync && !row.resumed) sync->Written();
    std::lock_guard<std::mutex> lock(mutex);
    ++progress.done;
    if (row.resumed) ++progress.skipped;
    if (row.exit_code != 0) ++progress.failed;
    rows[k] = std::move(row);
    progress.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (options.progress) options.progress(progress);
  });

  history.Finish();  // every record written before the run is reported
  if (sync) sync->Finish();
  BatchRun run;
  for (auto& r : rows) {
    if (!r) {
      run.interrupted = true;
      continue;
    }
    if (r->exit_code != 0) ++run.failed;
    run.rows.push_back(std::move(*r));
  }
  return run;
}

}  // namespace incal
