#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <regex>

#include "args.h"
#include "base/errors.h"
#include "commands.h"
#include "progress_throttle.h"
#include "io/output_set.h"
#include "io/paths.h"
#include "jobs/bench.h"
#include "jobs/bench_outputs.h"

namespace incal {
namespace cli {
namespace {

// The commit of the source tree the suite lives in, for bench.json.
std::string GitCommit(const std::string& suite_path) {
  const std::string dir = std::filesystem::absolute(suite_path).parent_path().string();
  const std::string cmd = "git -C '" + dir + "' rev-parse --short=12 HEAD 2>/dev/null";
  FILE* p = ::popen(cmd.c_str(), "r");
  if (p == nullptr) return "";
  char buf[64] = "";
  const bool ok = std::fgets(buf, sizeof buf, p) != nullptr;
  ::pclose(p);
  std::string s = ok ? buf : "";
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  return s;
}

// --speed: the Google Benchmark speed cases, installed beside incal as
// incal_benchmarks; --out FILE keeps their JSON.
int RunSpeed(const Args& args) {
  args.ExpectPositionals(0, "incal bench --speed [--out FILE.json] [--filter REGEX]");
  std::vector<std::string> argv = {"", "--benchmark_counters_tabular=true"};  // [0]: below
  if (args.Has("--filter")) {
    // Google Benchmark reports a bad pattern and exits 0 with nothing run: checked here
    // the way it compiles it (POSIX extended; a leading '-' negates).
    const std::string filter = args.Value("--filter");
    try {
      std::regex(filter.rfind('-', 0) == 0 ? filter.substr(1) : filter, std::regex::extended);
    } catch (const std::regex_error& e) {
      throw UsageError("incal bench --speed: --filter '" + filter + "': not a valid regular expression (" + e.what() +
                       ")");
    }
    argv.push_back("--benchmark_filter=" + filter);
  }
  if (args.Has("--out")) {
    // Its folder is made as for every --out; one that cannot be is exit 6 before anything runs.
    const std::filesystem::path out = AbsoluteNormalPath(args.Value("--out"));
    EnsureWritableFolder(out.parent_path().string());
    if (std::filesystem::is_directory(out))
      throw OutputError(out.string() + ": is a folder; --out names the JSON file to write");
    argv.push_back("--benchmark_out=" + out.string());
    argv.push_back("--benchmark_out_format=json");
  }
  char self[4096];
  const ssize_t n = ::readlink("/proc/self/exe", self, sizeof self - 1);
  if (n <= 0) throw UsageError("incal bench --speed: cannot find the incal executable's folder");
  self[n] = '\0';
  const std::filesystem::path exe = std::filesystem::path(self).parent_path() / "incal_benchmarks";
  if (!std::filesystem::exists(exe))
    throw UsageError("incal bench --speed: " + exe.string() + " is not installed (build the benchmarks target)");
  argv[0] = exe.string();
  std::vector<char*> c;
  for (auto& a : argv) c.push_back(a.data());
  c.push_back(nullptr);
  std::fflush(stdout);
  ::execv(c[0], c.data());
  throw UsageError("incal bench --speed: cannot run " + exe.string());
}

int RunBenchCommand(const std::vector<std::string>& argv) {
  Args args("bench", argv, {"--out", "--jobs", "--set", "--plugin-path", "--filter"}, {"--quick", "--quiet", "--speed"});
  if (args.Flag("--speed")) return RunSpeed(args);
  args.ExpectPositionals(1, "incal bench SUITE [--out DIR] [--jobs N] [--quick] [--plugin-path DIR]");
  const int jobs = args.Jobs();
  BenchSuite suite = LoadBenchSuite(args.positionals()[0], args.Values("--set"));
  if (args.Has("--out")) suite.output_dir = AbsoluteNormalPath(args.Value("--out"));
  PluginRegistry plugins = LoadPlugins(args.Values("--plugin-path"));
  BenchOptions options;
  options.jobs = jobs;
  options.quick = args.Flag("--quick");
  options.commit = GitCommit(suite.path);
  options.command = "incal bench";
  for (const auto& a : argv) options.command += " " + a;
  const bool quiet = args.Flag("--quiet");
  ProgressThrottle throttle(quiet, std::chrono::seconds(1));
  options.progress = [&](size_t done, size_t total) {
    if (!throttle.Due(done == total)) return;
    std::fprintf(stderr, "[%zu/%zu scenario tools]\n", done, total);
  };
  const BenchResult r = RunBench(suite, plugins, options);
  WriteBenchOutputs(r, suite.output_dir);
  if (!quiet) std::printf("%s", BenchMarkdown(r).c_str());
  if (!quiet) std::printf("wrote %s/{bench.json,bench.md,bench.html}\n", suite.output_dir.c_str());
  if (r.ExitCode() != 0) std::fprintf(stderr, "incal bench: some contestants failed on some tools; bench.md says why\n");
  return r.ExitCode();
}

}  // namespace

const Command kBenchCommand = {
    "bench", "score models and solvers on standard simulated scenarios (accuracy, sigmas, speed)",
    "usage: incal bench SUITE [--out DIR] [--jobs N] [--quick] [--set KEY=VALUE ...] [--plugin-path DIR]\n"
    "                         [--quiet]\n"
    "       incal bench --speed [--out FILE.json] [--filter REGEX]\n\n"
    "Runs every scenario x contestant of SUITE (YAML, see benchmarks/suite.yaml and docs/bench.md) on\n"
    "the suite's number of simulated tools (--quick: quick_tools), each fit the same as `incal fit`,\n"
    "and writes bench.json (with machine, date, commit and command), bench.md (leaderboards) and\n"
    "bench.html into output.dir (or --out DIR), then prints the leaderboards. --plugin-path adds\n"
    "plugin folders, so an out-of-tree plugin enters as a contestant. --jobs N runs N simulated tools\n"
    "at a time (default: the hardware threads); accuracy figures do not depend on N, times do.\n"
    "--speed runs the speed benchmarks instead (incal_benchmarks, installed beside incal: named\n"
    "cases Solve/<model>/<solver>/<stations>, Fit/..., Evaluate/..., ReadCsv, WriteStationsCsv,\n"
    "Batch/...); --out keeps their Google Benchmark JSON.\n"
    "Exit codes: 0 every contestant converged on every tool; 1 some did not (bench.md says why);\n"
    "2 usage or config error; 3 data error; 4 plugin error; 5 internal error; 6 outputs not written.\n",
    RunBenchCommand};

}  // namespace cli
}  // namespace incal
