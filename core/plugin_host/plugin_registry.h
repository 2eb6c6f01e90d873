// Finds plugin shared libraries by file name and opens only those asked for.
//
// A plugin of kind K and name N is the file incal_K_N.so (K = model or
// solver). Search order (docs/cli.md, "Plugins"): the directories given
// explicitly (--plugin-path), then INCAL_PLUGIN_PATH (colon-separated), then
// the plugin folder of this incal: <dir of the executable>/../lib/incal/plugins
// when it exists (the build tree mirrors the install tree, so a build-tree
// incal finds the build tree's plugins and an installed one the installed
// plugins), otherwise the install prefix's folder compiled in (for programs
// that link the library from elsewhere).
//
// Constructing a registry only lists directories: no library is opened.
// Find() opens one library, the first file of that name in search order, and
// caches it; List() opens every library of a kind; ProbeAll() first opens
// each library in a child process, so that a library that crashes the loader
// (a truncated file: SIGBUS inside dlopen) is reported instead of killing the
// caller. Libraries are opened RTLD_NOW | RTLD_LOCAL and never unloaded, so
// no instance can outlive its code. A library with a wrong ABI version, no
// entry symbol, a NULL in a required table entry or a declared name that
// differs from its file name is refused and listed in Broken().
//
// Thread safety: Find and List may be called from several threads at once.
#ifndef INCAL_PLUGIN_REGISTRY_H_
#define INCAL_PLUGIN_REGISTRY_H_

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "incal/plugin_abi.h"

namespace incal {

struct LoadedPlugin {
  std::string path;
  const incal_plugin* plugin = nullptr;  // in the library, which the registry keeps open until it is destroyed
};

struct BrokenPlugin {
  std::string path;
  std::string reason;
};

// Opens one library and checks its entry point and tables. On failure
// returns false and sets *reason (for a version mismatch naming both).
bool LoadPluginFile(const std::string& path, LoadedPlugin* out, std::string* reason);

// Checks a plugin description without opening anything: version, size,
// kind, name, and that every required function pointer is set. Returns ""
// or what is wrong.
std::string ValidatePluginDescription(const incal_plugin& plugin);

// The ABI minor version a plugin declares (0 for a 2.0 description, which
// ends before abi_minor): the host reads no table entry a later minor
// version added.
uint32_t PluginAbiMinor(const incal_plugin& plugin);

class PluginRegistry {
 public:
  // The default search path with `explicit_dirs` first.
  static std::vector<std::string> SearchPath(const std::vector<std::string>& explicit_dirs = {});

  explicit PluginRegistry(const std::vector<std::string>& search_dirs = SearchPath());
  PluginRegistry(const PluginRegistry&) = delete;
  PluginRegistry& operator=(const PluginRegistry&) = delete;
  PluginRegistry(PluginRegistry&&) = default;

  // The plugin of that kind and name, opened on first use. Absent:
  // ConfigError naming `key`, with what is available and a suggestion;
  // PluginError when the library is there but refused.
  const LoadedPlugin& Find(incal_plugin_kind kind, const std::string& name, const std::string& key = "") const;
  // Names available by file name (nothing is opened).
  std::vector<std::string> Names(incal_plugin_kind kind) const;
  // Opens every library of a kind in-process; refused ones go to Broken().
  std::vector<const LoadedPlugin*> List(incal_plugin_kind kind) const;
  // Opens every library, each first probed in a child process (fork), then
  // in-process if the probe succeeded. For `incal plugins`.
  void ProbeAll() const;
  // With it set, Find probes a library in a child process the first time it
  // opens it, as ProbeAll does, so that a library whose initialisation
  // crashes is refused (PluginError) instead of killing the caller; but
  // only while this process has a single thread, since a child forked from
  // several threads may hang in the loader, and only for libraries from
  // outside incal's own plugin folder (those built and installed with it
  // cost no probe: 4 ms of a 25 ms fit). The command line sets it and opens
  // its plugins before it starts any thread; the library leaves it unset
  // for its host programs (Python, which has threads of its own).
  void set_probe_in_child(bool on) { probe_in_child_ = on; }

  std::vector<BrokenPlugin> Broken() const;
  const std::vector<std::string>& Warnings() const { return warnings_; }
  const std::vector<std::string>& Directories() const { return dirs_; }
  // Every library opened in this process so far, in order.
  std::vector<std::string> Opened() const;

 private:
  struct Candidate {
    incal_plugin_kind kind;
    std::string name, path;
    bool own = false;  // in this incal's own plugin folder, installed with it
  };
  struct Entry {
    bool tried = false;
    LoadedPlugin plugin;  // plugin == nullptr when refused
    std::string reason;
  };
  Entry& Open(const Candidate& c, bool probe_first) const;

  std::vector<std::string> dirs_;
  std::vector<Candidate> candidates_;  // first per kind and name, in search order
  std::vector<std::string> warnings_;
  mutable std::unique_ptr<std::mutex> mutex_ = std::make_unique<std::mutex>();
  mutable std::map<std::string, Entry> entries_;  // by path
  mutable std::vector<std::string> opened_;
  bool probe_in_child_ = false;
};

const char* PluginKindName(incal_plugin_kind kind);

// The process-wide lock the host holds around every call into a plugin that
// declares INCAL_CONCURRENCY_SERIAL (plugin_abi.h).
std::mutex& SerialPluginMutex(const incal_plugin* plugin);
// Held around a call into `plugin`: SerialPluginMutex for a serial plugin,
// nothing for a reentrant one.
inline std::unique_lock<std::mutex> SerialLock(const incal_plugin* plugin) {
  if (plugin->concurrency != INCAL_CONCURRENCY_SERIAL) return {};
  return std::unique_lock<std::mutex>(SerialPluginMutex(plugin));
}

}  // namespace incal

#endif  // INCAL_PLUGIN_REGISTRY_H_
