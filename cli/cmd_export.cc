#include <cstdio>

#include "args.h"
#include "commands.h"
#include "export/export.h"
#include "io/output_set.h"

namespace incal {
namespace cli {
namespace {

int RunExport(const std::vector<std::string>& argv) {
  Args args("export", argv, {"--format", "--out", "--data", "--plugin-path"}, {"--float", "--approximate", "--force"});
  args.ExpectPositionals(1, "incal export COEFFICIENTS --format F [--out PATH]");
  if (!args.Has("--format")) throw UsageError("incal export: --format F is required (c, json, imu_tk, ardupilot, csv)");
  const std::string format = args.Value("--format");
  if (format == "c" && !args.Has("--out"))
    throw UsageError("incal export --format c: --out DIR is required (it writes three files)");
  ExportOptions options;
  if (args.Has("--data")) options.data_path = args.Value("--data");
  options.force = args.Flag("--force");
  options.single_precision = args.Flag("--float");
  options.approximate = args.Flag("--approximate");
  PluginRegistry plugins = LoadPlugins(args.Values("--plugin-path"));
  const ExportResult r = Export(args.positionals()[0], format, options, plugins);
  for (const auto& w : r.warnings) std::fprintf(stderr, "incal export: warning: %s\n", w.c_str());
  for (const auto& n : r.notes) std::fprintf(stderr, "incal export: %s\n", n.c_str());
  if (format == "c") {
    std::vector<std::string> owned;
    for (const auto& f : r.files) owned.push_back(f.name);
    WriteOutputSet(args.Value("--out"), r.files, owned);
    std::fprintf(stderr, "wrote %s/{incal_calibration.h, incal_calibration.c, incal_calibration_test.c}\n",
                 args.Value("--out").c_str());
  } else if (args.Has("--out")) {
    WriteFileAtomically(args.Value("--out"), r.files[0].content);
    std::fprintf(stderr, "wrote %s\n", args.Value("--out").c_str());
  } else if (std::fwrite(r.files[0].content.data(), 1, r.files[0].content.size(), stdout) !=
                 r.files[0].content.size() ||
             std::fflush(stdout) != 0) {
    throw OutputError("standard output: cannot write the export");
  }
  return 0;
}

}  // namespace

const Command kExportCommand = {
    "export", "write a calibration in the forms firmware and other programs load",
    "usage: incal export COEFFICIENTS --format F [--out PATH] [--data CSV] [--float] [--approximate]\n"
    "                    [--force] [--plugin-path DIR]\n\n"
    "Writes the coefficients a fit wrote (coefficients.yaml) in format F (docs/export.md):\n"
    "  c          a C99 header and source (libm only) with incal_correct() and incal_angles(), and a\n"
    "             test main with test vectors from the fit's stations; --out DIR is required, and\n"
    "             --float writes float32 code and states its worst error over those stations\n"
    "  json       the normal form: names, units, the direction of the model, temperature terms\n"
    "  imu_tk     imu_tk's calibration text for the accelerometer (a = T K (r - b))\n"
    "  ardupilot  a .param file: compass offsets and soft-iron matrix, accelerometer offsets and\n"
    "             scales; a model not in that form is refused unless --approximate, which writes\n"
    "             the closest such form and reports the angle and field errors it introduces\n"
    "  csv        one row per coefficient: name, value, sigma, unit, kind\n"
    "Without --out the text goes to stdout. Every export names the incal version, the\n"
    "coefficients file's SHA-256, the model and the fit's status. The fit's stations (for c and\n"
    "--approximate) are read from the data its report.json names, or from --data CSV.\n"
    "Coefficients from a fit that did not converge, an edited coefficients file and one written\n"
    "by another incal version are refused unless --force, which warns on stderr.\n"
    "Exit codes: 0; 2 usage or config error (unknown format, a model without the normal form or\n"
    "not expressible in F); 3 data error; 4 plugin load error; 5 internal error; 6 --out could\n"
    "not be written.\n",
    RunExport};

}  // namespace cli
}  // namespace incal
