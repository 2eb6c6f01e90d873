#include <cstdio>
#include <filesystem>
#include <optional>

#include "args.h"
#include "commands.h"
#include "base/sha256.h"
#include "certificate/certificate.h"
#include "certificate/certificate_json.h"
#include "fit/fit.h"
#include "history/history_db.h"
#include "history/record_of_fit.h"
#include "io/paths.h"
#include "outputs/fit_outputs.h"

namespace incal {
namespace cli {
namespace {

int RunFit(const std::vector<std::string>& argv) {
  Args args("fit", argv, {"--out", "--data", "--set", "--plugin-path", "--jobs", "--record"}, {"--quiet", "--allow-weak"});
  args.ExpectPositionals(1, "incal fit CONFIG [--data CSV] [--out DIR] [--set KEY=VALUE ...]");
  std::vector<std::string> overrides = args.Values("--set");
  if (args.Has("--data")) overrides.push_back("dataset.path=" + args.Value("--data"));  // relative to the cwd
  FitConfig config = LoadFitConfig(args.positionals()[0], overrides);
  if (args.Flag("--allow-weak")) config.allow_weak = true;
  config.threads = args.Jobs();
  if (args.Has("--out")) config.output_dir = AbsoluteNormalPath(args.Value("--out"));
  if (args.Has("--record")) config.history_db = AbsoluteNormalPath(args.Value("--record"));
  PluginRegistry plugins = LoadPlugins(args.Values("--plugin-path"));
  if (config.certificate.enabled) ReadToolCode(config.certificate.toolcode);  // its errors before the fit
  if (!config.history_db.empty()) HistoryDb(config.history_db, HistoryDb::Mode::kWrite);  // and the database's
  FitResult result = Fit(config, plugins);
  std::optional<Certificate> certificate;
  std::vector<OutputFile> extra;
  if (config.certificate.enabled) {
    certificate = Certify(result, ToCoefficientsFile(result).ToYaml(), plugins);
    extra = CertificateFiles(*certificate, result);
  }
  std::string written;  // the certificate's files, for the last line
  for (const OutputFile& f : extra) written += "," + f.name;
  const std::string manifest_sha256 =
      WriteFitOutputs(result, config.output_dir, Durability::kSyncEach, config.threads, std::move(extra));
  // Recorded only once the set is complete, naming its manifest.
  bool recorded = false;
  if (!config.history_db.empty()) {
    CalibrationRecord record = RecordOfFit(result, certificate ? (certificate->pass() ? "pass" : "fail") : "",
                                           manifest_sha256, config.output_dir);
    record.config_sha256 = FileSha256(config.config_path);
    record.data_sha256 = FileSha256(result.data->path);
    recorded = HistoryDb(config.history_db, HistoryDb::Mode::kWrite).Record(record);
  }
  if (!args.Flag("--quiet")) {  // --quiet: nothing on stdout; errors still on stderr
    std::printf("%s", SummaryText(result).c_str());
    if (certificate) std::printf("%s", CertificateSummary(*certificate).c_str());
    std::printf("wrote %s/{coefficients.yaml,report.json,stations.csv,report.html%s%s}\n", config.output_dir.c_str(),
                result.static_detection ? ",intervals.csv" : "", written.c_str());
    if (!config.history_db.empty())
      std::printf("%s in %s\n", recorded ? "recorded" : "already recorded", config.history_db.c_str());
  }
  if (result.ExitCode() != 0)
    std::fprintf(stderr, "incal fit: the fit is not usable as it stands: %s\n", result.status_message.c_str());
  if (!certificate) return result.ExitCode();
  if (result.ExitCode() == 0 && !certificate->pass())
    std::fprintf(stderr, "incal fit: the tool fails its certificate (%s): %s\n", certificate->tool_code.path.c_str(),
                 certificate->failed.front().c_str());
  return CertificateExitCode(result, *certificate);
}

}  // namespace

const Command kFitCommand = {
    "fit", "fit one dataset as a config says",
    "usage: incal fit CONFIG [--data CSV] [--out DIR] [--set KEY=VALUE ...] [--allow-weak]\n"
    "                        [--plugin-path DIR] [--jobs N] [--quiet] [--record DB]\n\n"
    "Fits the dataset named in CONFIG (YAML, see configs/fit.yaml; --data CSV fits another file)\n"
    "and writes coefficients.yaml, report.json, stations.csv and report.html into output.dir (or --out DIR),\n"
    "then prints a before/after table of DEV, RB and AZIM errors. --set overrides a config key by\n"
    "its path, e.g.\n"
    "  --set solver.plugin=ceres-lm --set model.plugin=full-matrix --set evaluation.holdout=none\n"
    "Paths given on the command line (--data, --out, --set dataset.path=, --set output.dir=) are\n"
    "relative to the current directory; paths inside CONFIG are relative to CONFIG's folder.\n"
    "--allow-weak (or model.allow_weak: true) holds coefficients the data do not determine at\n"
    "nominal, one at a time from the highest-order end, and says so in the report.\n"
    "--jobs N: threads for reading, checking, solving, evaluating the stations and writing the\n"
    "outputs (default: the hardware threads); the numbers and files do not depend on N.\n"
    "With a certificate section, also writes certificate.json, .html and .pdf (with Chromium): the\n"
    "tool judged against its tool code (docs/certificate.md).\n"
    "--record DB (or history.db in CONFIG) records the calibration in the history database DB\n"
    "once its outputs are complete (docs/history.md).\n"
    "Exit codes: 0 converged; 1 not converged, failed, rank-deficient or weak coefficients (outputs\n"
    "say so); 2 usage or config error; 3 data error; 4 plugin load error; 5 internal error;\n"
    "6 outputs could not be written; 7 the fit is usable but the tool fails its certificate. On exit codes 2-5 nothing is written; the output directory\n"
    "always holds the previous complete set of outputs or the new one, never a mix.\n",
    RunFit};

}  // namespace cli
}  // namespace incal
