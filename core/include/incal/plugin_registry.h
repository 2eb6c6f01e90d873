// Finds and loads plugin shared libraries (files named incal_*.so).
//
// Search order (spec/cli.md): the directories given explicitly
// (--plugin-path), then INCAL_PLUGIN_PATH (colon-separated), then
// <dir of the running executable>/../lib/incal/plugins (the build tree
// mirrors the install tree, so this one rule finds the build tree's plugins
// before installing and the installed ones after), then the build tree's
// plugin directory and the install prefix's, as compiled in (for programs
// that link the library from elsewhere, such as tests).
//
// Libraries are opened RTLD_NOW | RTLD_LOCAL and never unloaded, so no
// instance can outlive its code. A library with a wrong ABI version or no
// entry symbol is refused and listed in Broken(); a name found twice is
// resolved to the first in search order and reported in Warnings().
#ifndef INCAL_PLUGIN_REGISTRY_H_
#define INCAL_PLUGIN_REGISTRY_H_

#include <string>
#include <vector>

#include "incal/plugin_abi.h"

namespace incal {

struct LoadedPlugin {
  std::string path;
  const incal_plugin* plugin = nullptr;
};

struct BrokenPlugin {
  std::string path;
  std::string reason;
};

// Opens one library and checks its entry point. On failure returns false and
// sets *reason (naming the file and, for a version mismatch, both versions).
bool LoadPluginFile(const std::string& path, LoadedPlugin* out, std::string* reason);

class PluginRegistry {
 public:
  // The default search path with `explicit_dirs` first.
  static std::vector<std::string> SearchPath(const std::vector<std::string>& explicit_dirs = {});

  explicit PluginRegistry(const std::vector<std::string>& search_dirs = SearchPath());

  // The plugin of that kind and name. Absent: ConfigError naming `key`, with
  // what is available and a suggestion; PluginError instead when a refused
  // library's file name carries the name (it is there but cannot be used).
  const LoadedPlugin& Find(incal_plugin_kind kind, const std::string& name, const std::string& key = "") const;
  std::vector<const LoadedPlugin*> List(incal_plugin_kind kind) const;
  const std::vector<BrokenPlugin>& Broken() const { return broken_; }
  const std::vector<std::string>& Warnings() const { return warnings_; }
  const std::vector<std::string>& Directories() const { return dirs_; }

 private:
  std::vector<std::string> dirs_;
  std::vector<LoadedPlugin> plugins_;
  std::vector<BrokenPlugin> broken_;
  std::vector<std::string> warnings_;
};

const char* PluginKindName(incal_plugin_kind kind);

}  // namespace incal

#endif  // INCAL_PLUGIN_REGISTRY_H_
