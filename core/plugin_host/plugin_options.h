// Options as a config gives them to a plugin: key/text pairs, checked
// against the keys the plugin declares before the plugin sees them.
#ifndef INCAL_PLUGIN_OPTIONS_H_
#define INCAL_PLUGIN_OPTIONS_H_

#include <string>
#include <utility>
#include <vector>

#include "incal/plugin_abi.h"

namespace incal {

using OptionList = std::vector<std::pair<std::string, std::string>>;

// A plugin chosen by name, with its options (model:, solver:).
struct PluginChoice {
  std::string plugin;
  OptionList options;
};

// Checks option keys against the plugin's list; ConfigError naming
// `path.key` with a suggestion, and how to clear options left over from
// another plugin, otherwise.
void CheckPluginOptionKeys(const incal_plugin& plugin, const OptionList& options, const std::string& path);

// The plugin's renamed options (pairs "old", "new", NULL-terminated), or
// NULL: also for a description from before the field (struct_size).
const char* const* RenamedOptions(const incal_plugin& plugin);

// The options with each old key the plugin declares renamed given its new
// name, and a deprecation warning (base/warnings.h) naming `path.old` and
// the new key; ConfigError if both names are given.
OptionList RenameDeprecatedOptions(const incal_plugin& plugin, const OptionList& options, const std::string& path);

// C view of an option list (pointers into `options`, which must outlive it).
std::vector<incal_option> ToCOptions(const OptionList& options);

}  // namespace incal

#endif  // INCAL_PLUGIN_OPTIONS_H_
