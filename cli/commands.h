// The subcommands of `incal`: each lives in its own file and is listed in
// the table in main.cc.
#ifndef INCAL_CLI_COMMANDS_H_
#define INCAL_CLI_COMMANDS_H_

#include <string>
#include <vector>

#include "fit/fit_config.h"
#include "plugin_host/plugin_registry.h"

namespace incal {
namespace cli {

struct Command {
  const char* name;
  const char* summary;
  const char* help;  // full text for `incal <cmd> --help`
  int (*run)(const std::vector<std::string>& args);
};

extern const Command kFitCommand;
extern const Command kApplyCommand;
extern const Command kExportCommand;
extern const Command kHistoryCommand;
extern const Command kCompareCommand;
extern const Command kBatchCommand;
extern const Command kBenchCommand;
extern const Command kSimulateCommand;
extern const Command kDesignCommand;
extern const Command kPluginsCommand;

// The plugin registry with --plugin-path entries first; prints its warnings
// (a plugin file found in two directories) to stderr. Opens nothing.
PluginRegistry LoadPlugins(const std::vector<std::string>& explicit_dirs);
// Opens the model and solver plugins a config names, while the process has
// one thread, so that each is probed in a child first (a library that
// crashes while opening is refused, not fatal). A plugin that cannot be
// opened is left for the fit to report.
void OpenPluginsOf(const FitConfig& config, const PluginRegistry& plugins);

}  // namespace cli
}  // namespace incal

#endif  // INCAL_CLI_COMMANDS_H_
