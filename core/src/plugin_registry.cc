#include "incal/plugin_registry.h"

#include <dlfcn.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <set>

#include "incal/errors.h"
#include "incal/yaml_util.h"

namespace incal {
namespace fs = std::filesystem;

const char* PluginKindName(incal_plugin_kind kind) {
  return kind == INCAL_PLUGIN_MODEL ? "model" : "solver";
}

bool LoadPluginFile(const std::string& path, LoadedPlugin* out, std::string* reason) {
  void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* e = dlerror();
    *reason = std::string("cannot be loaded: ") + (e ? e : "unknown dlopen error");
    return false;
  }
  auto entry = reinterpret_cast<incal_plugin_entry_fn>(dlsym(handle, INCAL_PLUGIN_ENTRY_SYMBOL));
  if (entry == nullptr) {
    *reason = "has no entry symbol " INCAL_PLUGIN_ENTRY_SYMBOL "; is it an incal plugin?";
    dlclose(handle);
    return false;
  }
  const incal_plugin* p = entry();
  if (p == nullptr) {
    *reason = "its entry point returned no plugin description";
    dlclose(handle);
    return false;
  }
  if (p->abi_version != INCAL_PLUGIN_ABI_VERSION) {
    *reason = "was built for plugin interface version " + std::to_string(p->abi_version) +
              ", this incal supports version " + std::to_string(INCAL_PLUGIN_ABI_VERSION) + "; rebuild the plugin";
    dlclose(handle);
    return false;
  }
  if (p->struct_size != sizeof(incal_plugin) || p->name == nullptr || p->name[0] == '\0' ||
      (p->kind == INCAL_PLUGIN_MODEL && p->model == nullptr) ||
      (p->kind == INCAL_PLUGIN_SOLVER && p->solver == nullptr) ||
      (p->kind != INCAL_PLUGIN_MODEL && p->kind != INCAL_PLUGIN_SOLVER)) {
    *reason = "has a malformed plugin description (size, name, kind or function table)";
    dlclose(handle);
    return false;
  }
  // Never dlclose a loaded plugin: instances and static strings point into it.
  out->path = path;
  out->plugin = p;
  return true;
}

std::vector<std::string> PluginRegistry::SearchPath(const std::vector<std::string>& explicit_dirs) {
  std::vector<std::string> dirs = explicit_dirs;
  if (const char* env = std::getenv("INCAL_PLUGIN_PATH")) {
    std::string s = env;
    size_t start = 0;
    while (start <= s.size()) {
      size_t colon = s.find(':', start);
      std::string d = s.substr(start, colon == std::string::npos ? std::string::npos : colon - start);
      if (!d.empty()) dirs.push_back(d);
      if (colon == std::string::npos) break;
      start = colon + 1;
    }
  }
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) dirs.push_back((exe.parent_path() / ".." / "lib" / "incal" / "plugins").lexically_normal().string());
#ifdef INCAL_BUILD_PLUGIN_DIR
  dirs.push_back(INCAL_BUILD_PLUGIN_DIR);
#endif
#ifdef INCAL_INSTALL_PLUGIN_DIR
  dirs.push_back(INCAL_INSTALL_PLUGIN_DIR);
#endif
  return dirs;
}

PluginRegistry::PluginRegistry(const std::vector<std::string>& search_dirs) {
  std::set<std::string> seen_dirs;
  for (const auto& d : search_dirs) {
    std::error_code ec;
    fs::path canon = fs::weakly_canonical(d, ec);
    const std::string key = ec ? d : canon.string();
    if (!seen_dirs.insert(key).second) continue;
    dirs_.push_back(d);
    if (!fs::is_directory(d, ec)) continue;
    std::vector<std::string> files;
    for (const auto& e : fs::directory_iterator(d, ec)) {
      const std::string name = e.path().filename().string();
      if (name.rfind("incal_", 0) == 0 && name.size() > 3 && name.substr(name.size() - 3) == ".so")
        files.push_back(e.path().string());
    }
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      LoadedPlugin p;
      std::string reason;
      if (!LoadPluginFile(f, &p, &reason)) {
        broken_.push_back({f, reason});
        continue;
      }
      auto dup = std::find_if(plugins_.begin(), plugins_.end(), [&](const LoadedPlugin& q) {
        return q.plugin->kind == p.plugin->kind && std::string(q.plugin->name) == p.plugin->name;
      });
      if (dup != plugins_.end()) {
        warnings_.push_back(std::string(PluginKindName(static_cast<incal_plugin_kind>(p.plugin->kind))) +
                            " plugin '" + p.plugin->name + "' is in both " + dup->path + " and " + f +
                            "; using the first");
        continue;
      }
      plugins_.push_back(p);
    }
  }
}

const LoadedPlugin& PluginRegistry::Find(incal_plugin_kind kind, const std::string& name,
                                         const std::string& key) const {
  for (const auto& p : plugins_)
    if (p.plugin->kind == static_cast<uint32_t>(kind) && name == p.plugin->name) return p;
  std::vector<std::string> names;
  std::string available;
  for (const auto* p : List(kind)) {
    names.emplace_back(p->plugin->name);
    available += (available.empty() ? "" : ", ") + names.back();
  }
  std::string msg = (key.empty() ? "" : key + ": ") + "unknown " + PluginKindName(kind) + " plugin '" + name + "'";
  const std::string close = ClosestMatch(name, names);
  if (!close.empty()) msg += "; did you mean '" + close + "'?";
  msg += " (available: " + (available.empty() ? std::string("none") : available) + "; searched ";
  for (size_t i = 0; i < dirs_.size(); ++i) msg += (i ? ":" : "") + dirs_[i];
  msg += ")";
  // A refused library whose file name carries the requested name is most
  // likely the plugin the user meant: that is a load error, not a typo.
  bool refused_match = false;
  for (const auto& b : broken_) {
    msg += "\n  refused " + b.path + ": " + b.reason;
    if (fs::path(b.path).filename().string().find(name) != std::string::npos) refused_match = true;
  }
  if (refused_match) throw PluginError(msg);
  throw ConfigError(msg);
}

std::vector<const LoadedPlugin*> PluginRegistry::List(incal_plugin_kind kind) const {
  std::vector<const LoadedPlugin*> out;
  for (const auto& p : plugins_)
    if (p.plugin->kind == static_cast<uint32_t>(kind)) out.push_back(&p);
  return out;
}

}  // namespace incal
