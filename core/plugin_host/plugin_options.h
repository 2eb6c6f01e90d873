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

// C view of an option list (pointers into `options`, which must outlive it).
std::vector<incal_option> ToCOptions(const OptionList& options);

}  // namespace incal

#endif  // INCAL_PLUGIN_OPTIONS_H_
