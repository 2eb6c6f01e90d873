#include <cstdio>
#include <memory>

#include "args.h"
#include "commands.h"
#include "incal/errors.h"
#include "incal/json_writer.h"
#include "incal/model.h"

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

int RunPlugins(const std::vector<std::string>& argv) {
  Args args("plugins", argv, {"--plugin-path"}, {"--json"});
  args.ExpectPositionals(0, "incal plugins [--json]");
  PluginRegistry reg(PluginRegistry::SearchPath(args.Values("--plugin-path")));
  reg.ProbeAll();  // each library first in a child process: a crashing one is reported, not fatal
  JsonWriter j;
  std::string text;
  j.BeginObject().Key("plugin_abi_version").Value(static_cast<long>(INCAL_PLUGIN_ABI_VERSION));
  for (incal_plugin_kind kind : {INCAL_PLUGIN_MODEL, INCAL_PLUGIN_SOLVER}) {
    j.Key(kind == INCAL_PLUGIN_MODEL ? "models" : "solvers").BeginArray();
    text += kind == INCAL_PLUGIN_MODEL ? "models:\n" : "solvers:\n";
    for (const LoadedPlugin* p : reg.List(kind)) {
      j.BeginObject().Key("name").Value(p->plugin->name).Key("description").Value(p->plugin->description);
      j.Key("file").Value(p->path);
      text += "  " + std::string(p->plugin->name) + ": " + p->plugin->description + "\n    file: " + p->path + "\n";
      j.Key("options").BeginArray();
      for (const auto& l : Lines(p->plugin->options_help)) {
        j.Value(l);
        text += "    option " + l + "\n";
      }
      j.EndArray();
      if (kind == INCAL_PLUGIN_MODEL) {
        // Coefficients of the default configuration.
        Model m(*p, {}, "defaults");
        j.Key("coefficients").BeginArray();
        std::string names;
        for (size_t i = 0; i < m.num_parameters(); ++i) {
          j.BeginObject().Key("name").Value(m.parameter_names()[i]).Key("group").Value(GroupName(m.group(i))).EndObject();
          names += (i ? " " : "") + m.parameter_names()[i];
        }
        j.EndArray();
        text += "    coefficients (" + std::to_string(m.num_parameters()) + ", default options): " + names + "\n";
      } else {
        j.Key("supports_bounds").Value(p->plugin->solver->supports_bounds != 0);
      }
      j.EndObject();
    }
    j.EndArray();
  }
  const std::vector<BrokenPlugin> broken = reg.Broken();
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
    "from the file name, a truncated file, or a library that crashes when opened: each library is\n"
    "opened first in a child process). Exit code 4 when a library was refused.\n",
    RunPlugins};

}  // namespace cli
}  // namespace incal
