#include <cstdio>
#include <memory>

#include "args.h"
#include "base/errors.h"
#include "base/json_writer.h"
#include "commands.h"
#include "plugin_host/model.h"

namespace incal {
namespace cli {
namespace {

std::vector<std::string> Lines(const char* text) {
  std::vector<std::string> out;
  std::string s = text ? text : "";
  size_t start = 0;
  while (start < s.size()) {
    size_t nl = s.find('\n', start);
    out.push_back(s.substr(start, nl == std::string::npos ? std::string::npos : nl - start));
    if (nl == std::string::npos) break;
    start = nl + 1;
  }
  return out;
}

// What is listed of one plugin, gathered before anything is printed: a
// plugin whose answers cannot be read is listed as refused instead.
struct PluginInfo {
  const LoadedPlugin* plugin = nullptr;
  std::vector<std::string> options;
  std::vector<std::pair<std::string, std::string>> coefficients;  // name, group (models, default options)
  bool exportable = false;  // models: states the normal form (incal export)
};

PluginInfo Describe(const LoadedPlugin& p, incal_plugin_kind kind) {
  PluginInfo info;
  info.plugin = &p;
  info.options = Lines(p.plugin->options_help);
  if (kind == INCAL_PLUGIN_MODEL) {
    Model m(p, {}, "defaults");
    for (size_t i = 0; i < m.num_parameters(); ++i) info.coefficients.emplace_back(m.parameter_names()[i], GroupName(m.group(i)));
    info.exportable = m.has_normal_form();
  }
  return info;
}

// One plugin's entry, in the JSON and in the text.
void WritePluginEntry(const LoadedPlugin& lp, incal_plugin_kind kind, const PluginInfo& info, JsonWriter& j,
                      std::string* text) {
  const incal_plugin& p = *lp.plugin;
  const char* concurrency = p.concurrency == INCAL_CONCURRENCY_SERIAL ? "serial" : "reentrant";
  j.BeginObject().Key("name").Value(p.name).Key("description").Value(p.description).Key("file").Value(lp.path);
  j.Key("concurrency").Value(concurrency);
  *text += "  " + std::string(p.name) + ": " + p.description + "\n    file: " + lp.path + "\n    concurrency: " +
           concurrency + (p.concurrency == INCAL_CONCURRENCY_SERIAL ? " (one call at a time, serialised by incal)" : "") +
           "\n";
  j.Key("options").BeginArray();
  for (const auto& l : info.options) {
    j.Value(l);
    *text += "    option " + l + "\n";
  }
  j.EndArray();
  if (kind == INCAL_PLUGIN_MODEL) {
    j.Key("coefficients").BeginArray();
    std::string names;
    for (const auto& c : info.coefficients) {
      j.BeginObject().Key("name").Value(c.first).Key("group").Value(c.second).EndObject();
      names += (names.empty() ? "" : " ") + c.first;
    }
    j.EndArray();
    *text += "    coefficients (" + std::to_string(info.coefficients.size()) + ", default options): " + names + "\n";
    j.Key("normal_form").Value(info.exportable);
    *text += std::string("    normal form (incal export): ") + (info.exportable ? "yes" : "no") + "\n";
  } else {
    j.Key("supports_bounds").Value(p.solver->supports_bounds != 0);
  }
  j.EndObject();
}

int RunPlugins(const std::vector<std::string>& argv) {
  Args args("plugins", argv, {"--plugin-path"}, {"--json"});
  args.ExpectPositionals(0, "incal plugins [--json]");
  PluginRegistry reg(PluginRegistry::SearchPath(args.Values("--plugin-path")));
  reg.ProbeAll();  // each library first in a child process: a crashing one is reported, not fatal
  std::vector<BrokenPlugin> broken = reg.Broken();
  JsonWriter j;
  std::string text;
  j.BeginObject().Key("plugin_abi_version").Value(static_cast<long>(INCAL_PLUGIN_ABI_VERSION));
  j.Key("plugin_abi_minor_version").Value(static_cast<long>(INCAL_PLUGIN_ABI_MINOR_VERSION));
  for (incal_plugin_kind kind : {INCAL_PLUGIN_MODEL, INCAL_PLUGIN_SOLVER}) {
    j.Key(kind == INCAL_PLUGIN_MODEL ? "models" : "solvers").BeginArray();
    text += kind == INCAL_PLUGIN_MODEL ? "models:\n" : "solvers:\n";
    for (const LoadedPlugin* lp : reg.List(kind)) {
      PluginInfo info;
      try {
        info = Describe(*lp, kind);
      } catch (const std::exception& e) {
        broken.push_back({lp->path, std::string("could not be described: ") + e.what()});
        continue;
      }
      WritePluginEntry(*lp, kind, info, j, &text);
    }
    j.EndArray();
  }
  j.Key("refused").BeginArray();
  for (const auto& b : broken) {
    j.BeginObject().Key("file").Value(b.path).Key("reason").Value(b.reason).EndObject();
    text += "refused " + b.path + ": " + b.reason + "\n";
  }
  j.EndArray();
  j.Key("warnings").BeginArray();
  for (const auto& w : reg.Warnings()) {
    j.Value(w);
    text += "warning: " + w + "\n";
  }
  j.EndArray();
  j.Key("search_path").BeginArray();
  for (const auto& d : reg.Directories()) j.Value(d);
  j.EndArray();
  j.EndObject();
  std::printf("%s", args.Flag("--json") ? j.str().c_str() : text.c_str());
  return broken.empty() ? 0 : kExitPlugin;
}

}  // namespace

const Command kPluginsCommand = {
    "plugins", "list the model and solver plugins found",
    "usage: incal plugins [--json] [--plugin-path DIR]\n\n"
    "Lists every model and solver plugin on the search path (--plugin-path, INCAL_PLUGIN_PATH,\n"
    "<bin>/../lib/incal/plugins), with coefficients and options, and any library refused\n"
    "(wrong plugin-interface version, missing entry point, NULL table entries, a name that differs\n"
    "from the file name, a truncated file, a library that crashes when opened, or one whose\n"
    "description cannot be read). Each library is opened first in a child process.\n"
    "Exit code 4 when a library was refused.\n",
    RunPlugins};

}  // namespace cli
}  // namespace incal
