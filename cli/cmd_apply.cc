#include <cstdio>
#include <memory>

#include "args.h"
#include "commands.h"
#include "io/output_set.h"
#include "jobs/apply.h"
#include "outputs/fit_outputs.h"

namespace incal {
namespace cli {
namespace {

int RunApply(const std::vector<std::string>& argv) {
  Args args("apply", argv, {"--coefficients", "--data", "--out", "--plugin-path", "--jobs"}, {"--force"});
  args.ExpectPositionals(0, "incal apply --coefficients FILE --data CSV [--out CSV]");
  if (!args.Has("--coefficients") || !args.Has("--data"))
    throw UsageError("incal apply: --coefficients FILE and --data CSV are both required");
  PluginRegistry plugins = LoadPlugins(args.Values("--plugin-path"));
  // Streamed a block of rows at a time: memory stays constant for any size,
  // and --out appears atomically only when every row is written.
  std::unique_ptr<AtomicFileWriter> file;
  if (args.Has("--out")) file = std::make_unique<AtomicFileWriter>(args.Value("--out"));
  auto sink = [&](const std::string& text) {
    if (file) {
      file->Write(text);
    } else if (std::fwrite(text.data(), 1, text.size(), stdout) != text.size()) {
      throw OutputError("standard output: cannot write the corrected rows");
    }
  };
  const ApplySummary r = ApplyStreaming(args.Value("--coefficients"), args.Value("--data"), plugins,
                                        args.Flag("--force"), sink, 4096, args.Jobs());
  for (const auto& w : r.warnings) std::fprintf(stderr, "incal apply: warning: %s\n", w.c_str());
  if (file) {
    file->Commit();
    std::fprintf(stderr, "wrote %zu rows to %s\n", r.rows, args.Value("--out").c_str());
  } else if (std::fflush(stdout) != 0) {
    throw OutputError("standard output: cannot write the corrected rows");
  }
  if (r.has_angles && r.errors.inc.n > 0) {  // a magnetometer alone has no angles
    const AngleErrorStats& s = r.errors;
    std::fprintf(stderr, "angle errors (deg): DEV (inc) rms %.4f max %.4f | RB (tf) rms %.4f max %.4f (n=%zu)",
                 s.inc.rms, s.inc.max_abs, s.tf.rms, s.tf.max_abs, s.tf.n);
    if (r.has_magnetic) std::fprintf(stderr, " | AZIM (azi) rms %.4f max %.4f", s.azi.rms, s.azi.max_abs);
    std::fprintf(stderr, "\n");
  }
  return 0;
}

}  // namespace

const Command kApplyCommand = {
    "apply", "apply fitted coefficients to raw data",
    "usage: incal apply --coefficients FILE --data CSV [--out CSV] [--force] [--plugin-path DIR]\n"
    "                   [--jobs N]\n\n"
    "Corrects every row of CSV with the coefficients a fit wrote (coefficients.yaml) and writes\n"
    "station,Gx,Gy,Gz,Bx,By,Bz,inc,tf,azi,g_total,b_total,dip (plus inc_ref, tf_ref, azi_ref,\n"
    "d_inc, d_tf, d_azi and tf_azi_excluded when the data has stand angles) to --out, or to\n"
    "stdout. The data is read with the column names and axis mapping the fit used. Coefficients\n"
    "from a fit that did not converge (status not_converged or failed), and a coefficients file\n"
    "changed after incal wrote it (its values_sha256 or its set's manifest does not match), are\n"
    "refused with exit code 2 unless --force, which warns on stderr.\n"
    "A '# serial: ...' line in CSV that differs from the fit's tool.serial gives a warning.\n"
    "The rows are streamed in blocks, corrected and formatted on --jobs N threads (default: the\n"
    "hardware threads); the output does not depend on N.\n"
    "Exit codes: 0; 2 usage or config error; 3 data error (also coefficients that make a corrected\n"
    "field infinite); 4 plugin load error; 5 internal error; 6 --out could not be written.\n",
    RunApply};

}  // namespace cli
}  // namespace incal
