#include "plugin_host/plugin_options.h"

#include <algorithm>
#include <cstddef>

#include "base/errors.h"
#include "base/text_match.h"
#include "base/warnings.h"

namespace incal {

void CheckPluginOptionKeys(const incal_plugin& plugin, const OptionList& options, const std::string& path) {
  std::vector<std::string> allowed;
  for (const char* const* k = plugin.option_names; k && *k; ++k) allowed.emplace_back(*k);
  for (const auto& o : options) {
    if (std::find(allowed.begin(), allowed.end(), o.first) != allowed.end()) continue;
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    // The usual cause: the plugin was swapped (--set model.plugin=...) and
    // the config still carries the previous plugin's options.
    const std::string section = path.substr(path.rfind(' ') == std::string::npos ? 0 : path.rfind(' ') + 1);
    throw ConfigError(path + "." + o.first + ": unknown option of plugin '" + plugin.name + "'" +
                      DidYouMean(o.first, allowed) + " (valid: " + (list.empty() ? "none" : list) +
                      "); if it belongs to another plugin, remove it or clear the options with --set " + section +
                      "={}");
  }
}

const char* const* RenamedOptions(const incal_plugin& plugin) {
  return plugin.struct_size >= offsetof(incal_plugin, renamed_options) + sizeof(plugin.renamed_options)
             ? plugin.renamed_options
             : nullptr;
}

OptionList RenameDeprecatedOptions(const incal_plugin& plugin, const OptionList& options, const std::string& path) {
  const char* const* renamed = RenamedOptions(plugin);
  if (renamed == nullptr) return options;
  OptionList out = options;
  for (auto& o : out) {
    for (const char* const* r = renamed; r[0] && r[1]; r += 2) {
      if (o.first != r[0]) continue;
      const std::string new_key = r[1];
      for (const auto& other : options)
        if (other.first == new_key)
          throw ConfigError(path + "." + o.first + " and ." + new_key + " are one option of plugin '" + plugin.name +
                            "' under its old and new name; keep " + new_key);
      Warn(path + "." + o.first + " is deprecated: plugin '" + plugin.name + "' calls it " + new_key);
      o.first = new_key;
      break;
    }
  }
  return out;
}

std::vector<incal_option> ToCOptions(const OptionList& options) {
  std::vector<incal_option> out;
  for (const auto& o : options) out.push_back({o.first.c_str(), o.second.c_str()});
  return out;
}

}  // namespace incal
