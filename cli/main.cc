// incal: one executable, subcommands in a table (see commands.h).
#include <malloc.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <new>
#include <string>
#include <vector>

#include "base/errors.h"
#include "commands.h"
#include "incal/version.h"

namespace incal {
namespace cli {

PluginRegistry LoadPlugins(const std::vector<std::string>& explicit_dirs) {
  PluginRegistry registry(PluginRegistry::SearchPath(explicit_dirs));
  for (const auto& w : registry.Warnings()) std::fprintf(stderr, "incal: warning: %s\n", w.c_str());
  registry.set_probe_in_child(true);  // a library that crashes while opening is refused, not fatal
  return registry;
}

void OpenPluginsOf(const FitConfig& config, const PluginRegistry& plugins) {
  for (auto [kind, name] : {std::pair{INCAL_PLUGIN_MODEL, config.model.plugin}, {INCAL_PLUGIN_SOLVER, config.solver.plugin}}) {
    try {
      plugins.Find(kind, name);
    } catch (const Error&) {
      // reported where the config is used, with its key
    }
  }
}

namespace {

const Command* const kCommands[] = {&kFitCommand, &kCompareCommand, &kBatchCommand, &kBenchCommand, &kDesignCommand, &kApplyCommand, &kExportCommand, &kHistoryCommand, &kSimulateCommand, &kPluginsCommand};

void PrintHelp() {
  std::printf(
      "incal: calibration of directional survey tools (accelerometer + magnetometer triads)\n\n"
      "usage: incal <command> [options]\n\ncommands:\n");
  for (const Command* c : kCommands) std::printf("  %-10s %s\n", c->name, c->summary);
  std::printf(
      "  %-10s %s\n\n"
      "Every command accepts --plugin-path DIR (repeatable) and --help; `incal --version` prints the version.\n"
      "Exit codes: 0 success, 1 fit did not converge, is rank-deficient or has weak coefficients,\n"
      "2 usage or config error, 3 input data error, 4 plugin load error, 5 internal error (a bug: please\n"
      "report it with the command and its input), 6 outputs could not be written.\n",
      "help", "this text; `incal <command> --help` for one command");
}

// One command, every failure an exit code (docs/cli.md) with its message.
int RunCommand(const Command& c, const std::vector<std::string>& args) {
  try {
    const int code = c.run(args);
    // What was printed must have reached its destination (a full disk or
    // a closed pipe is an I/O error too).
    if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
      std::fprintf(stderr, "incal %s: error: standard output: cannot write: %s\n", c.name, std::strerror(errno));
      return kExitOutput;
    }
    return code;
  } catch (const Error& e) {
    std::fprintf(stderr, "incal %s: error: %s\n", c.name, e.what());
    return e.code();
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr,
                 "incal %s: out of memory: the input or the requested size is too large for this machine's memory "
                 "(see docs/formats.md, \"Input limits\"). Nothing was written.\n",
                 c.name);
    return kExitInternal;
  } catch (const std::exception& e) {
    std::fprintf(stderr,
                 "incal %s: internal error: %s\nThis is a bug in incal (or a plugin); please report it with the "
                 "command line and its input files. Nothing was written.\n",
                 c.name, e.what());
    return kExitInternal;
  } catch (...) {
    std::fprintf(stderr, "incal %s: internal error: an unknown exception\nThis is a bug; please report it.\n", c.name);
    return kExitInternal;
  }
}

// `incal`, `incal help [command]`, `--help`, `-h`: the help asked for, or
// -1 when argv asks for something else.
int HelpAsked(int argc, char** argv) {
  if (argc >= 2 && std::strcmp(argv[1], "help") != 0 && std::strcmp(argv[1], "--help") != 0 &&
      std::strcmp(argv[1], "-h") != 0)
    return -1;
  if (argc >= 3 && std::strcmp(argv[1], "help") == 0) {
    for (const Command* c : kCommands)
      if (std::strcmp(c->name, argv[2]) == 0) {
        std::printf("%s", c->help);
        return 0;
      }
  }
  PrintHelp();
  return argc < 2 ? kExitUsage : 0;
}

}  // namespace
}  // namespace cli
}  // namespace incal

int main(int argc, char** argv) {
  using namespace incal::cli;
#ifdef __GLIBC__
  // Arrays of 256 kB and more (the per-station vectors of a large fit) come
  // from the system and go back to it when freed. glibc's default raises
  // this threshold after the first such free and then keeps freed arrays in
  // its heap, which added about 30 bytes per station to a fit's peak
  // resident memory (docs/decisions.md).
  mallopt(M_MMAP_THRESHOLD, 256 * 1024);
#endif
  const int help = HelpAsked(argc, argv);
  if (help >= 0) return help;
  if (std::strcmp(argv[1], "--version") == 0 || std::strcmp(argv[1], "version") == 0) {
    std::printf("incal %s (plugin interface %u.%u)\n", INCAL_VERSION, INCAL_PLUGIN_ABI_VERSION,
                INCAL_PLUGIN_ABI_MINOR_VERSION);
    return 0;
  }
  const std::string name = argv[1];
  std::vector<std::string> args(argv + 2, argv + argc);
  for (const Command* c : kCommands) {
    if (name != c->name) continue;
    for (const auto& a : args)
      if (a == "--help" || a == "-h") {
        std::printf("%s", c->help);
        return 0;
      }
    return RunCommand(*c, args);
  }
  std::fprintf(stderr, "incal: unknown command '%s'; run `incal help`\n", name.c_str());
  return incal::kExitUsage;
}
