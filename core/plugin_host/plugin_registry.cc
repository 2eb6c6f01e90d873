#include "plugin_host/plugin_registry.h"

#include <dlfcn.h>
#include <elf.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>

#include "base/errors.h"
#include "base/text_match.h"
#include "plugin_host/plugin_options.h"

namespace incal {
namespace fs = std::filesystem;

namespace {
// fork() copies only the calling thread; with others running, the child may
// inherit a lock one of them held (the loader's, malloc's) and hang in dlopen.
bool OneThread() {
  std::error_code ec;
  size_t threads = 0;
  for (auto it = fs::directory_iterator("/proc/self/task", ec); !ec && it != fs::directory_iterator(); it.increment(ec))
    ++threads;
  return !ec && threads == 1;
}
}  // namespace

const char* PluginKindName(incal_plugin_kind kind) {
  return kind == INCAL_PLUGIN_MODEL ? "model" : "solver";
}

namespace {

// A truncated or cut-short shared library makes dlopen fault (SIGBUS) while
// mapping it, which no caller can catch. Every part the loader maps must lie
// inside the file: checked from the ELF headers before dlopen.
// The ELF header's class, byte order and machine of this process's own
// executable: a library built for another architecture is refused by name
// (dlopen says "No such file or directory" of it).
bool OwnElfHeader(Elf64_Ehdr* out) {
  static const std::pair<bool, Elf64_Ehdr> own = [] {
    Elf64_Ehdr eh{};
    std::ifstream in("/proc/self/exe", std::ios::binary);
    const bool ok = in.read(reinterpret_cast<char*>(&eh), sizeof eh) && std::memcmp(eh.e_ident, ELFMAG, SELFMAG) == 0;
    return std::make_pair(ok, eh);
  }();
  *out = own.second;
  return own.first;
}

std::string CheckElfExtent(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "cannot be read";
  in.seekg(0, std::ios::end);
  const auto size = static_cast<uint64_t>(in.tellg());
  in.seekg(0);
  Elf64_Ehdr eh{};
  if (size < sizeof eh || !in.read(reinterpret_cast<char*>(&eh), sizeof eh) ||
      std::memcmp(eh.e_ident, ELFMAG, SELFMAG) != 0)
    return "is not an ELF shared library";
  Elf64_Ehdr own{};
  if (OwnElfHeader(&own) && (eh.e_ident[EI_CLASS] != own.e_ident[EI_CLASS] ||
                             eh.e_ident[EI_DATA] != own.e_ident[EI_DATA] || eh.e_machine != own.e_machine))
    return "was built for another architecture (ELF " +
           std::string(eh.e_ident[EI_CLASS] == ELFCLASS32 ? "32" : "64") + "-bit, machine " +
           std::to_string(eh.e_machine) + "; this incal is machine " + std::to_string(own.e_machine) +
           "); rebuild the plugin for this one";
  if (eh.e_ident[EI_CLASS] != ELFCLASS64) return "is not a 64-bit ELF library";
  auto beyond = [&](uint64_t offset, uint64_t length) { return offset > size || length > size - offset; };
  if (beyond(eh.e_phoff, uint64_t(eh.e_phnum) * eh.e_phentsize) ||
      (eh.e_shoff != 0 && beyond(eh.e_shoff, uint64_t(eh.e_shnum) * eh.e_shentsize)))
    return "is truncated (its ELF headers point past the end of the file, " + std::to_string(size) + " bytes)";
  for (unsigned i = 0; i < eh.e_phnum; ++i) {
    Elf64_Phdr ph{};
    in.seekg(static_cast<std::streamoff>(eh.e_phoff + uint64_t(i) * eh.e_phentsize));
    if (!in.read(reinterpret_cast<char*>(&ph), sizeof ph)) return "is truncated (program headers unreadable)";
    if (ph.p_type == PT_LOAD && beyond(ph.p_offset, ph.p_filesz))
      return "is truncated (a loadable segment ends past the end of the file, " + std::to_string(size) + " bytes)";
  }
  return "";
}

// incal_<kind>_<name>.so -> kind and name; false for other files.
bool ParseFileName(const std::string& file, incal_plugin_kind* kind, std::string* name) {
  const std::string suffix = ".so";
  if (file.size() <= suffix.size() || file.compare(file.size() - suffix.size(), suffix.size(), suffix) != 0)
    return false;
  for (incal_plugin_kind k : {INCAL_PLUGIN_MODEL, INCAL_PLUGIN_SOLVER}) {
    const std::string prefix = std::string("incal_") + PluginKindName(k) + "_";
    if (file.compare(0, prefix.size(), prefix) != 0) continue;
    *name = file.substr(prefix.size(), file.size() - prefix.size() - suffix.size());
    *kind = k;
    return !name->empty();
  }
  return false;
}

std::string FileOf(incal_plugin_kind kind, const std::string& name) {
  return std::string("incal_") + PluginKindName(kind) + "_" + name + ".so";
}

bool DeclaresOption(const incal_plugin& p, const char* key) {
  for (const char* const* k = p.option_names; k && *k; ++k)
    if (std::strcmp(*k, key) == 0) return true;
  return false;
}

// Each pair renames an undeclared key to a declared one.
std::string CheckRenamedOptions(const incal_plugin& p) {
  const char* const* r = RenamedOptions(p);
  for (; r && r[0]; r += 2) {
    if (r[1] == nullptr) return std::string("renames option '") + r[0] + "' to nothing (renamed_options holds pairs)";
    if (DeclaresOption(p, r[0]))
      return std::string("renames option '") + r[0] + "', which it still declares in option_names";
    if (!DeclaresOption(p, r[1]))
      return std::string("renames option '") + r[0] + "' to '" + r[1] + "', which is not in option_names";
  }
  return "";
}

}  // namespace

uint32_t PluginAbiMinor(const incal_plugin& p) { return p.struct_size >= sizeof(incal_plugin) ? p.abi_minor : 0; }

std::string ValidatePluginDescription(const incal_plugin& p) {
  if (p.abi_version != INCAL_PLUGIN_ABI_VERSION)
    return "was built for plugin interface version " + std::to_string(p.abi_version) +
           ", this incal supports version " + std::to_string(INCAL_PLUGIN_ABI_VERSION) + "; rebuild the plugin";
  // Version 2.0 descriptions end at concurrency (before renamed_options) or
  // at renamed_options (before abi_minor).
  constexpr size_t kWithoutRenames = offsetof(incal_plugin, renamed_options);
  constexpr size_t kWithoutMinor = offsetof(incal_plugin, abi_minor);
  if (p.struct_size != sizeof(incal_plugin) && p.struct_size != kWithoutRenames && p.struct_size != kWithoutMinor)
    return "has a plugin description of " + std::to_string(p.struct_size) + " bytes; expected " +
           std::to_string(sizeof(incal_plugin)) + " (or " + std::to_string(kWithoutMinor) + " or " +
           std::to_string(kWithoutRenames) + " from version 2.0)";
  if (p.kind != INCAL_PLUGIN_MODEL && p.kind != INCAL_PLUGIN_SOLVER)
    return "declares an unknown plugin kind " + std::to_string(p.kind);
  if (p.name == nullptr || p.name[0] == '\0') return "has no name";
  if (p.concurrency != INCAL_CONCURRENCY_REENTRANT && p.concurrency != INCAL_CONCURRENCY_SERIAL)
    return "declares an unknown concurrency " + std::to_string(p.concurrency);
  if (p.description == nullptr) return "has no description";
  std::vector<std::string> missing;
  auto need = [&](const void* f, const char* entry) {
    if (f == nullptr) missing.emplace_back(entry);
  };
  if (p.kind == INCAL_PLUGIN_MODEL) {
    const incal_model_api* m = p.model;
    if (m == nullptr) return "is a model plugin without a model function table";
    need(reinterpret_cast<const void*>(m->create), "create");
    need(reinterpret_cast<const void*>(m->destroy), "destroy");
    need(reinterpret_cast<const void*>(m->triads), "triads");
    need(reinterpret_cast<const void*>(m->num_parameters), "num_parameters");
    need(reinterpret_cast<const void*>(m->parameter_name), "parameter_name");
    need(reinterpret_cast<const void*>(m->parameter_group), "parameter_group");
    need(reinterpret_cast<const void*>(m->parameter_kind), "parameter_kind");
    need(reinterpret_cast<const void*>(m->parameter_axis), "parameter_axis");
    need(reinterpret_cast<const void*>(m->triad_columns), "triad_columns");
    need(reinterpret_cast<const void*>(m->num_constants), "num_constants");
    need(reinterpret_cast<const void*>(m->constant_name), "constant_name");
    need(reinterpret_cast<const void*>(m->prepare), "prepare");
    need(reinterpret_cast<const void*>(m->get_constants), "get_constants");
    need(reinterpret_cast<const void*>(m->set_constants), "set_constants");
    need(reinterpret_cast<const void*>(m->nominal), "nominal");
    need(reinterpret_cast<const void*>(m->evaluate), "evaluate");
  } else {
    if (p.solver == nullptr) return "is a solver plugin without a solver function table";
    need(reinterpret_cast<const void*>(p.solver->solve), "solve");
  }
  if (!missing.empty()) {
    std::string list;
    for (const auto& m : missing) list += (list.empty() ? "" : ", ") + m;
    return "has NULL in required function table entries (" + list + "; see plugin_abi.h)";
  }
  return CheckRenamedOptions(p);
}

bool LoadPluginFile(const std::string& path, LoadedPlugin* out, std::string* reason) {
  const std::string extent = CheckElfExtent(path);
  if (!extent.empty()) {
    *reason = extent;
    return false;
  }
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
  *reason = p == nullptr ? "its entry point returned no plugin description" : ValidatePluginDescription(*p);
  if (reason->empty()) {
    incal_plugin_kind kind;
    std::string name;
    const std::string file = fs::path(path).filename().string();
    if (ParseFileName(file, &kind, &name) &&
        (kind != static_cast<incal_plugin_kind>(p->kind) || name != p->name))
      *reason = std::string("declares ") + PluginKindName(static_cast<incal_plugin_kind>(p->kind)) + " '" +
                p->name + "', but its file name says " + PluginKindName(kind) + " '" + name +
                "'; name the file " + FileOf(static_cast<incal_plugin_kind>(p->kind), p->name);
  }
  if (!reason->empty()) {
    dlclose(handle);
    return false;
  }
  // Never dlclose a loaded plugin: instances and static strings point into it.
  out->path = path;
  out->plugin = p;
  return true;
}

namespace {

// This incal's own plugin folder: beside its executable, else the install
// prefix's compiled in ("" when neither).
std::string OwnPluginDirectory() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  const fs::path own = ec ? fs::path() : (exe.parent_path() / ".." / "lib" / "incal" / "plugins").lexically_normal();
  if (!own.empty() && fs::is_directory(own, ec)) return own.string();
#ifdef INCAL_INSTALL_PLUGIN_DIR
  return INCAL_INSTALL_PLUGIN_DIR;
#else
  return "";
#endif
}

}  // namespace

std::vector<std::string> PluginRegistry::SearchPath(const std::vector<std::string>& explicit_dirs) {
  std::vector<std::string> dirs = explicit_dirs;
  if (const char* env = std::getenv("INCAL_PLUGIN_PATH")) {
    const std::string s = env;
    for (size_t start = 0, colon; start <= s.size(); start = colon + 1) {
      colon = s.find(':', start);
      if (colon == std::string::npos) colon = s.size();
      if (colon > start) dirs.push_back(s.substr(start, colon - start));
    }
  }
  const std::string own = OwnPluginDirectory();
  if (!own.empty()) dirs.push_back(own);
  return dirs;
}

PluginRegistry::PluginRegistry(const std::vector<std::string>& search_dirs) {
  std::error_code own_ec;
  const std::string own_dir = OwnPluginDirectory();
  const fs::path own = own_dir.empty() ? fs::path() : fs::weakly_canonical(own_dir, own_ec);
  std::set<std::string> seen_dirs;
  std::map<std::string, size_t> first_of_file;  // file name -> candidate index
  for (const auto& d : search_dirs) {
    std::error_code ec;
    const fs::path canon = fs::weakly_canonical(d, ec);
    if (!seen_dirs.insert(ec ? d : canon.string()).second) continue;
    dirs_.push_back(d);
    const bool is_own = !own.empty() && !ec && canon == own;
    if (!fs::is_directory(d, ec)) continue;
    std::vector<std::string> files;
    for (const auto& e : fs::directory_iterator(d, ec)) files.push_back(e.path().filename().string());
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      Candidate c;
      if (!ParseFileName(f, &c.kind, &c.name)) continue;
      c.path = (fs::path(d) / f).string();
      c.own = is_own;
      auto it = first_of_file.find(f);
      if (it != first_of_file.end()) {
        warnings_.push_back(std::string(PluginKindName(c.kind)) + " plugin '" + c.name + "' is in both " +
                            candidates_[it->second].path + " and " + c.path + "; using the first");
        continue;
      }
      first_of_file[f] = candidates_.size();
      candidates_.push_back(c);
    }
  }
}

PluginRegistry::Entry& PluginRegistry::Open(const Candidate& c, bool probe_first) const {
  Entry& e = entries_[c.path];
  if (e.tried) return e;
  e.tried = true;
  if (probe_first) {
    int fds[2];
    if (pipe(fds) == 0) {
      const pid_t pid = fork();
      if (pid == 0) {
        close(fds[0]);
        LoadedPlugin p;
        std::string reason;
        const bool ok = LoadPluginFile(c.path, &p, &reason);
        if (!ok && write(fds[1], reason.data(), reason.size()) < 0) _exit(2);
        _exit(ok ? 0 : 1);
      }
      close(fds[1]);
      std::string reason;
      char buf[512];
      ssize_t n;
      while (pid > 0 && (n = read(fds[0], buf, sizeof buf)) > 0) reason.append(buf, static_cast<size_t>(n));
      close(fds[0]);
      int status = 0;
      if (pid > 0 && waitpid(pid, &status, 0) == pid) {
        if (WIFSIGNALED(status)) {
          e.reason = std::string("crashed the loader with signal ") + std::to_string(WTERMSIG(status)) + " (" +
                     strsignal(WTERMSIG(status)) + ") while being opened in a probe process; the file is "
                     "corrupt or its initialisation faults";
          return e;
        }
        if (WIFEXITED(status) && WEXITSTATUS(status) != 0) {
          e.reason = reason.empty() ? "could not be opened in a probe process" : reason;
          return e;
        }
      }
    }
  }
  opened_.push_back(c.path);
  if (!LoadPluginFile(c.path, &e.plugin, &e.reason)) e.plugin = LoadedPlugin();
  return e;
}

const LoadedPlugin& PluginRegistry::Find(incal_plugin_kind kind, const std::string& name,
                                         const std::string& key) const {
  const std::string where = key.empty() ? "" : key + ": ";
  for (const auto& c : candidates_) {
    if (c.kind != kind || c.name != name) continue;
    std::lock_guard<std::mutex> lock(*mutex_);
    const Entry& e = Open(c, probe_in_child_ && !c.own && OneThread());
    if (e.plugin.plugin) return e.plugin;
    throw PluginError(where + PluginKindName(kind) + " plugin '" + name + "': refused " + c.path + ": " + e.reason);
  }
  const std::vector<std::string> names = Names(kind);
  std::string available;
  for (const auto& n : names) available += (available.empty() ? "" : ", ") + n;
  std::string msg = where + "unknown " + PluginKindName(kind) + " plugin '" + name + "'";
  const std::string close = ClosestMatch(name, names);
  if (!close.empty()) msg += "; did you mean '" + close + "'?";
  msg += " (available: " + (available.empty() ? std::string("none") : available) + "; looked for " +
         FileOf(kind, name) + " in ";
  for (size_t i = 0; i < dirs_.size(); ++i) msg += (i ? ":" : "") + dirs_[i];
  throw ConfigError(msg + ")");
}

std::vector<std::string> PluginRegistry::Names(incal_plugin_kind kind) const {
  std::vector<std::string> out;
  for (const auto& c : candidates_)
    if (c.kind == kind) out.push_back(c.name);
  return out;
}

std::vector<const LoadedPlugin*> PluginRegistry::List(incal_plugin_kind kind) const {
  std::lock_guard<std::mutex> lock(*mutex_);
  std::vector<const LoadedPlugin*> out;
  for (const auto& c : candidates_) {
    if (c.kind != kind) continue;
    const Entry& e = Open(c, false);
    if (e.plugin.plugin) out.push_back(&e.plugin);
  }
  return out;
}

void PluginRegistry::ProbeAll() const {
  std::lock_guard<std::mutex> lock(*mutex_);
  for (const auto& c : candidates_) Open(c, true);
}

std::vector<BrokenPlugin> PluginRegistry::Broken() const {
  std::lock_guard<std::mutex> lock(*mutex_);
  std::vector<BrokenPlugin> out;
  for (const auto& c : candidates_) {
    auto it = entries_.find(c.path);
    if (it != entries_.end() && it->second.tried && !it->second.plugin.plugin) out.push_back({c.path, it->second.reason});
  }
  return out;
}

std::mutex& SerialPluginMutex(const incal_plugin* plugin) {
  static std::mutex guard;
  static std::map<const incal_plugin*, std::unique_ptr<std::mutex>> mutexes;
  std::lock_guard<std::mutex> lock(guard);
  auto& m = mutexes[plugin];
  if (!m) m = std::make_unique<std::mutex>();
  return *m;
}

std::vector<std::string> PluginRegistry::Opened() const {
  std::lock_guard<std::mutex> lock(*mutex_);
  return opened_;
}

}  // namespace incal
