// Fits a dataset in-process with the library, as `incal fit CONFIG --out DIR`:
//   build/bin/incal_library_example configs/fit.yaml out/library
#include <cstdio>

#include "base/errors.h"
#include "fit/fit.h"
#include "fit/fit_config.h"
#include "outputs/fit_outputs.h"
#include "plugin_host/plugin_registry.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s CONFIG OUT_DIR\n", argv[0]);
    return 2;
  }
  try {
    // The plugins beside this executable (build/bin -> build/lib/incal/plugins),
    // then INCAL_PLUGIN_PATH; name a folder to look there first.
    incal::PluginRegistry plugins(incal::PluginRegistry::SearchPath());
    incal::FitConfig config = incal::LoadFitConfig(argv[1], {"solver.options.max_iterations=50"});
    incal::FitResult result = incal::Fit(config, plugins);  // errors throw; the fit's own verdict is a status
    incal::WriteFitOutputs(result, argv[2]);
    std::printf("%s: %s, %zu coefficients\n", incal::ToString(result.status), result.status_message.c_str(),
                result.coefficients.size());
    return result.ExitCode();
  } catch (const incal::Error& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return e.code();
  }
}
