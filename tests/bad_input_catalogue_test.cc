// The bad-input catalogue: every bad input incal knows of, each with the
// exit code it must give, the places its message must name, and no output
// written. One table, so a new case is one row.
#include <sys/stat.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <regex>
#include <set>

#include <gtest/gtest.h>

#include "base/errors.h"
#include "outputs/coefficients_file.h"
#include "test_support.h"

namespace incal {
namespace {

namespace fs = std::filesystem;

const char* const kFitConfig = test::kStandFitConfig;

// What a case may change: the stand's text, the config's text, and the
// case folder itself (for files that are not text at all).
struct Case {
  std::string name;
  std::function<void(std::string* stand, std::string* config, const fs::path& dir)> edit;
  std::string command;  // after `incal`; FIT = "fit fit.yaml"
  int exit_code;
  std::vector<std::string> fragments;
};

std::string Line(const std::string& text, size_t n) {
  std::stringstream in(text);
  std::string l;
  for (size_t i = 1; std::getline(in, l); ++i)
    if (i == n) return l;
  return "";
}
std::string ReplaceLine(const std::string& text, size_t n, const std::string& line) {
  std::stringstream in(text);
  std::string out, l;
  for (size_t i = 1; std::getline(in, l); ++i) out += (i == n ? line : l) + "\n";
  return out;
}
// Field k (0-based) of line n replaced.
std::string ReplaceField(const std::string& text, size_t n, size_t k, const std::string& value) {
  std::string l = Line(text, n);
  std::vector<std::string> f;
  for (size_t s = 0, c;; s = c + 1) {
    c = l.find(',', s);
    f.push_back(l.substr(s, c == std::string::npos ? std::string::npos : c - s));
    if (c == std::string::npos) break;
  }
  f[k] = value;
  std::string joined;
  for (size_t i = 0; i < f.size(); ++i) joined += (i ? "," : "") + f[i];
  return ReplaceLine(text, n, joined);
}
// Field k (0-based) of line n.
std::string Field(const std::string& text, size_t n, size_t k) {
  const std::string l = Line(text, n);
  size_t start = 0;
  for (size_t i = 0; i < k; ++i) start = l.find(',', start) + 1;
  return l.substr(start, l.find(',', start) - start);
}
std::string Scaled(const std::string& number, double factor) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.15g", std::stod(number) * factor);
  return buf;
}
std::string Replace(std::string s, const std::string& from, const std::string& to) {
  return std::regex_replace(s, std::regex(from), to);
}
void Rewrite(std::string* config, const std::string& from, const std::string& to) { *config = Replace(*config, from, to); }

// A copy of linear21's library whose ELF header says AArch64 (or x86-64 on
// an AArch64 host): a plugin built for another machine.
void OtherArchitecturePlugin(const fs::path& dir, const std::string& file) {
  fs::create_directories(dir);
  std::string elf = test::ReadFile(INCAL_BUILD_PLUGIN_DIR "/incal_model_linear21.so");
  ASSERT_GT(elf.size(), 20u);
  const uint16_t machine = static_cast<unsigned char>(elf[18]) | static_cast<unsigned char>(elf[19]) << 8;
  const uint16_t other = machine == 183 ? 62 : 183;  // EM_AARCH64, EM_X86_64
  elf[18] = static_cast<char>(other & 0xff), elf[19] = static_cast<char>(other >> 8);
  std::ofstream((dir / file).string(), std::ios::binary) << elf;
}

// A case's edit writing a one-scenario bench suite, with `contestant` added
// to its contestants, `simulate` to its simulate config and `scenario` to
// its scenario's keys.
std::function<void(std::string*, std::string*, const fs::path&)> BenchSuite(const std::string& contestant,
                                                                              const std::string& scenario,
                                                                              const std::string& simulate = "") {
  return [=](std::string*, std::string*, const fs::path& d) {
    test::WriteFile((d / "suite.yaml").string(),
                    "tools: 3\nquick_tools: 2\ncontestants:\n  - {name: a, model: {plugin: linear21}}\n" + contestant +
                        "scenarios:\n  - name: s\n    simulate: {seed: 1, reference: {gravity: 1.0, field_nT: "
                        "50000.0, dip_deg: 60.0}, model: {plugin: linear21}" + simulate + "}\n" + scenario);
  };
}

// A fit of the case's stand into d/cal, then its coefficients.yaml with
// coefficient `name` set to `value` by hand and the set's manifest removed.
void EditedCoefficients(const std::string& stand, const std::string& config, const fs::path& d, const std::string& name,
                        const std::string& value) {
  test::WriteFile((d / "data/stand.csv").string(), stand);  // the case's files are written after its edit
  test::WriteFile((d / "fit.yaml").string(), config);
  ASSERT_EQ(test::RunIncal("fit fit.yaml --out cal --quiet", d.string()).exit_code, 0);
  std::string c = test::ReadFile((d / "cal/coefficients.yaml").string());
  const std::string key = "{name: " + name + ", value: ";
  const size_t at = c.find(key) + key.size();
  c.replace(at, c.find(',', at) - at, value);
  test::WriteFile((d / "cal/coefficients.yaml").string(), c);
  fs::remove(d / "cal/incal-manifest.json");
}

// A fit of the case's stand into d/cal, then its coefficients changed by
// `edit` and written as incal writes them (checksum valid) to d/edited.yaml.
std::function<void(std::string*, std::string*, const fs::path&)> Refitted(
    const std::function<void(CoefficientsFile*)>& edit) {
  return [edit](std::string* stand, std::string* config, const fs::path& d) {
    test::WriteFile((d / "data/stand.csv").string(), *stand);
    test::WriteFile((d / "fit.yaml").string(), *config);
    ASSERT_EQ(test::RunIncal("fit fit.yaml --out cal --quiet", d.string()).exit_code, 0);
    CoefficientsFile c = CoefficientsFile::Read((d / "cal/coefficients.yaml").string());
    edit(&c);
    test::WriteFile((d / "edited.yaml").string(), c.ToYaml());
  };
}

// Nine levels of aliases, each ten of the one before: 10^9 nodes in 330 bytes.
std::string AliasBomb() {
  std::string s = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int level = 1; level < 9; ++level) {
    const std::string prev = "*a" + std::to_string(level - 1);
    s += "a" + std::to_string(level) + ": &a" + std::to_string(level) + " [" + prev;
    for (int k = 1; k < 10; ++k) s += ", " + prev;
    s += "]\n";
  }
  return s;
}
// A case's edit writing a YAML file whose first line holds an alias cycle.
std::function<void(std::string*, std::string*, const fs::path&)> WriteCycle(const std::string& name) {
  return [name](std::string*, std::string*, const fs::path& d) { test::WriteFile((d / name).string(), "x: &a [*a]\n"); };
}

// Columns of the simulated stand: station,inc,tf,azi,gx,gy,gz,bx,by,bz.
std::vector<Case> Catalogue() {
  using S = std::string;
  auto none = [](S*, S*, const fs::path&) {};
  // A certificate section judging the fit against tc.yaml with these terms.
  auto certify = [](const std::string& terms) {
    return [terms](S*, S* c, const fs::path& d) {
      test::WriteFile((d / "tc.yaml").string(), "name: test\nterms:\n  " + terms + "\n");
      *c += "certificate: {toolcode: tc.yaml}\n";
    };
  };
  return {
      // Dataset CSV
      {"missing column", [](S* s, S*, const fs::path&) { s->replace(s->find(",bz"), 3, ",bq"); }, "FIT", kExitData,
       {"stand.csv:1", "missing column 'bz'"}},
      {"NaN value", [](S* s, S*, const fs::path&) { *s = ReplaceField(*s, 5, 4, "nan"); }, "FIT", kExitData,
       {"stand.csv:5", "column 'gx'", "not a finite number"}},
      {"non-numeric value", [](S* s, S*, const fs::path&) { *s = ReplaceField(*s, 7, 9, "abc"); }, "FIT", kExitData,
       {"stand.csv:7", "column 'bz'", "'abc' is not a number"}},
      {"hexadecimal float", [](S* s, S*, const fs::path&) { *s = ReplaceField(*s, 6, 5, "0x1p3"); }, "FIT", kExitData,
       {"stand.csv:6", "column 'gy'", "hexadecimal"}},
      {"value out of double range", [](S* s, S*, const fs::path&) { *s = ReplaceField(*s, 6, 5, "1e999"); }, "FIT",
       kExitData, {"stand.csv:6", "column 'gy'"}},
      {"wrong field count", [](S* s, S*, const fs::path&) { *s = ReplaceLine(*s, 3, "S0002,15,45,0,1,2,3"); }, "FIT",
       kExitData, {"stand.csv:3", "7 fields; expected 10"}},
      {"duplicated header",
       [](S* s, S*, const fs::path&) { *s = ReplaceLine(*s, 1, "station,inc,tf,azi,gx,gy,gz,bx,by,gx"); }, "FIT",
       kExitData, {"stand.csv:1", "duplicated column name 'gx'"}},
      {"empty file", [](S* s, S*, const fs::path&) { *s = "# only a comment\n\n"; }, "FIT", kExitData,
       {"stand.csv", "empty"}},
      {"too few stations",
       [](S* s, S*, const fs::path&) { *s = Line(*s, 1) + "\n" + Line(*s, 2) + "\n" + Line(*s, 3) + "\n" + Line(*s, 4) + "\n"; },
       "FIT", kExitData, {"stand.csv", "fewer than the 21 free coefficients"}},
      {"NUL inside a field", [](S* s, S*, const fs::path&) { *s = ReplaceField(*s, 4, 0, std::string("S0\0003", 4)); },
       "FIT", kExitData, {"stand.csv:4", "NUL"}},
      {"invalid UTF-8 station name", [](S* s, S*, const fs::path&) { *s = ReplaceField(*s, 4, 0, "S\xff\xfe"); }, "FIT",
       kExitData, {"stand.csv:4", "UTF-8"}},
      {"unclosed quote", [](S* s, S*, const fs::path&) { *s = ReplaceField(*s, 4, 0, "\"S0003"); }, "FIT", kExitData,
       {"stand.csv:4", "not closed"}},
      {"quote inside an unquoted field", [](S* s, S*, const fs::path&) { *s = ReplaceField(*s, 4, 0, "S\"3"); }, "FIT",
       kExitData, {"stand.csv:4", "quote"}},
      {"CR-only line endings", [](S* s, S*, const fs::path&) { std::replace(s->begin(), s->end(), '\n', '\r'); },
       "FIT", kExitData, {"stand.csv:1", "CR alone"}},
      {"CR-only line endings in a batch manifest",
       [](S*, S*, const fs::path& d) {
         test::WriteFile((d / "m.csv").string(), "path,serial\rdata/stand.csv,A\r");
         test::WriteFile((d / "batch.yaml").string(), "base: fit.yaml\ndatasets: {manifest: m.csv}\n");
       },
       "batch batch.yaml --out simout", kExitData, {"m.csv:1", "CR alone"}},
      // Implausible data: would fit and be wrong.
      {"azimuth 720", [](S* s, S*, const fs::path&) { *s = ReplaceField(*s, 8, 3, "720"); }, "FIT", kExitData,
       {"stand.csv:8", "column 'azi'", "[0, 360]"}},
      {"azimuth -90", [](S* s, S*, const fs::path&) { *s = ReplaceField(*s, 8, 3, "-90"); }, "FIT", kExitData,
       {"stand.csv:8", "column 'azi'"}},
      {"azimuth 1e300", [](S* s, S*, const fs::path&) { *s = ReplaceField(*s, 8, 3, "1e300"); }, "FIT", kExitData,
       {"stand.csv:8", "column 'azi'"}},
      {"toolface 720", [](S* s, S*, const fs::path&) { *s = ReplaceField(*s, 9, 2, "720"); }, "FIT", kExitData,
       {"stand.csv:9", "column 'tf'"}},
      {"inclination 200", [](S* s, S*, const fs::path&) { *s = ReplaceField(*s, 9, 1, "200"); }, "FIT", kExitData,
       {"stand.csv:9", "column 'inc'"}},
      {"one absurd reading (1e308)", [](S* s, S*, const fs::path&) { *s = ReplaceField(*s, 10, 7, "1e308"); }, "FIT",
       kExitData, {"stand.csv:10", "bx, by, bz", "times the median"}},
      {"accelerometer and magnetometer columns swapped",
       [](S* s, S*, const fs::path&) { *s = ReplaceLine(*s, 1, "station,inc,tf,azi,bx,by,bz,gx,gy,gz"); }, "FIT",
       kExitData, {"stand.csv", "look swapped", "dataset.columns"}},
      {"wrong axis map", none, "FIT --set 'dataset.axes=[x, -y, -z]'", kExitData, {"stand.csv", "dataset.axes"}},
      {"a station typed 90 degrees off", [](S* s, S*, const fs::path&) { *s = ReplaceField(*s, 12, 1, "105"); },
       "FIT", kExitNotConverged, {"stand.csv:12", "away from its reference"}},
      // One bad station among 224 (line 8: S0007, inclination 15, toolface 270, a fit station): within
      // the plausibility limits and less than half a field off, so the fit bent itself round it and
      // exited 0. Its normalised residual is hundreds of noise sigmas, beyond
      // evaluation.max_normalised_residual. An inclination 45 degrees off moves gravity by 0.77 of
      // the field, which the half-a-field check already caught.
      {"one station with gx = 0", [](S* s, S*, const fs::path&) { *s = ReplaceField(*s, 8, 4, "0"); }, "FIT",
       kExitNotConverged, {"stand.csv:8", "station S0007", "noise sigmas", "robust loss"}},
      {"one station with a denormal gx", [](S* s, S*, const fs::path&) { *s = ReplaceField(*s, 8, 4, "4.9e-324"); },
       "FIT", kExitNotConverged, {"stand.csv:8", "station S0007", "noise sigmas"}},
      {"one station with gx halved",
       [](S* s, S*, const fs::path&) { *s = ReplaceField(*s, 8, 4, Scaled(Field(*s, 8, 4), 0.5)); }, "FIT",
       kExitNotConverged, {"stand.csv:8", "station S0007", "noise sigmas"}},
      {"a toolface typed 10 degrees off", [](S* s, S*, const fs::path&) { *s = ReplaceField(*s, 8, 2, "280"); },
       "FIT", kExitNotConverged, {"stand.csv:8", "station S0007", "noise sigmas"}},
      {"a toolface typed 45 degrees off", [](S* s, S*, const fs::path&) { *s = ReplaceField(*s, 8, 2, "315"); },
       "FIT", kExitNotConverged, {"stand.csv:8", "station S0007", "noise sigmas"}},
      {"an inclination typed 10 degrees off", [](S* s, S*, const fs::path&) { *s = ReplaceField(*s, 8, 1, "25"); },
       "FIT", kExitNotConverged, {"stand.csv:8", "station S0007", "noise sigmas"}},
      {"an inclination typed 45 degrees off", [](S* s, S*, const fs::path&) { *s = ReplaceField(*s, 8, 1, "60"); },
       "FIT", kExitNotConverged, {"stand.csv:8", "station S0007", "away from its reference"}},
      // Files that are not regular files, or too large.
      {"dataset is a directory", [](S*, S* c, const fs::path& d) { fs::create_directories(d / "dir.csv"); Rewrite(c, "data/stand.csv", "dir.csv"); },
       "FIT", kExitData, {"dir.csv", "a directory"}},
      {"dataset is a FIFO", [](S*, S* c, const fs::path& d) { ::mkfifo((d / "fifo.csv").c_str(), 0644); Rewrite(c, "data/stand.csv", "fifo.csv"); },
       "FIT", kExitData, {"fifo.csv", "FIFO"}},
      {"dataset is a character device", [](S*, S* c, const fs::path&) { Rewrite(c, "data/stand.csv", "/dev/zero"); },
       "FIT", kExitData, {"/dev/zero", "character device"}},
      {"dataset over dataset.max_mb",
       [](S* s, S*, const fs::path&) { *s = "#" + std::string(1100000, 'x') + "\n" + *s; }, "FIT --set dataset.max_mb=1",
       kExitData, {"stand.csv", "limit", "dataset.max_mb"}},
      {"missing dataset file", [](S*, S* c, const fs::path&) { Rewrite(c, "data/stand.csv", "data/none.csv"); }, "FIT",
       kExitData, {"none.csv", "cannot open"}},
      // Configs
      {"config is a directory", [](S*, S*, const fs::path& d) { fs::create_directories(d / "cfg.yaml"); },
       "fit cfg.yaml", kExitUsage, {"cfg.yaml", "a directory"}},
      {"YAML syntax error", [](S*, S* c, const fs::path&) { *c = "dataset: {path: data/stand.csv\nreference: [\n"; },
       "FIT", kExitUsage, {"fit.yaml:", "YAML syntax error"}},
      {"duplicated YAML key", [](S*, S* c, const fs::path&) { *c += "solver: {plugin: ipopt}\n"; }, "FIT", kExitUsage,
       {"fit.yaml:7", "solver", "duplicated key", "first at line 4"}},
      {"a config section of the wrong shape", [](S*, S* c, const fs::path&) { *c = "dataset: [1, 2]\n"; }, "FIT",
       kExitUsage, {"fit.yaml:1", "dataset: expected a map of keys; got a list"}},
      {"a key that is not text", [](S*, S* c, const fs::path&) { *c += "? [a, b]\n: 1\n"; }, "FIT", kExitUsage,
       {"fit.yaml", "plain text"}},
      // YAML aliases: one inside its own anchor's node made every reader recurse without end
      // (SIGSEGV); nested ones multiplied (480 bytes took more than 20 s).
      {"YAML alias cycle", [](S*, S* c, const fs::path&) { *c += "x: &a [*a]\n"; }, "FIT", kExitUsage,
       {"fit.yaml:7", "cycle"}},
      {"YAML alias bomb", [](S*, S* c, const fs::path&) { *c += AliasBomb(); }, "FIT", kExitUsage,
       {"fit.yaml:", "alias bomb"}},
      // A lone ',' hung every reader (found by fuzzing in CI): yaml-cpp returns an empty document
      // for it forever. A second document was silently dropped.
      {"a YAML file that is a lone ','", [](S*, S* c, const fs::path&) { *c = ","; }, "FIT", kExitUsage,
       {"fit.yaml:1", "a second YAML document"}},
      {"a second YAML document in a config", [](S*, S* c, const fs::path&) { *c += "---\nsolver: {plugin: ipopt}\n"; },
       "FIT", kExitUsage, {"fit.yaml:7", "a second YAML document", "one document"}},
      {"a coefficients file that is a lone ','",
       [](S*, S*, const fs::path& d) { test::WriteFile((d / "comma.yaml").string(), ","); },
       "apply --coefficients comma.yaml --data data/stand.csv --out simout.csv", kExitUsage,
       {"comma.yaml:1", "a second YAML document"}},
      {"YAML alias cycle in a --set value", none, "FIT --set 'tool.serial=&a [*a]'", kExitUsage, {"--set", "cycle"}},
      {"YAML alias cycle in a simulate config", WriteCycle("cycle.yaml"), "simulate cycle.yaml --out simout",
       kExitUsage, {"cycle.yaml:1", "cycle"}},
      {"YAML alias cycle in a compare config", WriteCycle("cycle.yaml"), "compare cycle.yaml --out simout",
       kExitUsage, {"cycle.yaml:1", "cycle"}},
      {"YAML alias cycle in a batch config", WriteCycle("cycle.yaml"), "batch cycle.yaml --out simout", kExitUsage,
       {"cycle.yaml:1", "cycle"}},
      {"YAML alias cycle in a bench suite", WriteCycle("cycle.yaml"), "bench cycle.yaml --out simout", kExitUsage,
       {"cycle.yaml:1", "cycle"}},
      // compare: a variant's holdout was silently replaced by the comparison's folds.
      {"a compare variant setting evaluation.holdout",
       [](S*, S*, const fs::path& d) {
         test::WriteFile((d / "cmp.yaml").string(), "base: fit.yaml\nvalidation: {kind: kfold, k: 3}\n"
                                                    "variants: [{name: a, set: {evaluation.holdout: {every: 3}}}]\n");
       },
       "compare cmp.yaml --out out", kExitUsage, {"cmp.yaml", "variants[0].set.evaluation.holdout", "same stations"}},
      {"a compare grid over evaluation with a holdout",
       [](S*, S*, const fs::path& d) {
         test::WriteFile((d / "cmp.yaml").string(), "base: fit.yaml\nvalidation: {kind: kfold, k: 3}\n"
                                                    "grid: {evaluation: [{holdout: none}]}\n");
       },
       "compare cmp.yaml --out out", kExitUsage, {"cmp.yaml", "grid.evaluation", "same stations"}},
      // bench: mistakes found only while fitting were failed contestants with exit 1.
      {"a bench contestant with every coefficient fixed",
       BenchSuite("  - {name: fixed, model: {plugin: linear21, fixed: [gravity, magnetic, alignment]}}\n", ""),
       "bench suite.yaml --quick --out out", kExitUsage, {"contestant fixed", "nothing is left to fit"}},
      {"a bench scenario of too many stations",
       BenchSuite("", "", ", schedule: {kind: random, count: 60000000}"), "bench suite.yaml --quick --out out",
       kExitUsage, {"suite.yaml", "would make 60000000 stations"}},
      {"a bench baseline with an unknown solver", BenchSuite("", "    baseline: {solver: {plugin: nope}}\n"),
       "bench suite.yaml --quick --out out", kExitUsage, {"baseline", "unknown solver plugin 'nope'"}},
      {"a bench scenario setting the dataset", BenchSuite("", "    fit: {dataset: {path: x.csv}}\n"),
       "bench suite.yaml --quick --out out", kExitUsage, {"scenarios[0].fit.dataset", "simulates each tool's data"}},
      {"bench --speed with a bad filter", none, "bench --speed --filter '(['", kExitUsage,
       {"--filter '(['", "not a valid regular expression"}},
      {"bench --speed --out under a file",
       [](S*, S*, const fs::path& d) { test::WriteFile((d / "afile").string(), ""); }, "bench --speed --out afile/x.json",
       kExitOutput, {"afile", "is a file"}},
      // apply
      {"a coefficient of 1e300 (forced past its checksum)",
       [](S* s, S* c, const fs::path& d) { EditedCoefficients(*s, *c, d, "K_Gx", "1e300"); },
       "apply --coefficients cal/coefficients.yaml --data data/stand.csv --force --out simout.csv", kExitData,
       {"cal/coefficients.yaml", "K_Gx = 1e+300", "infinite"}},
      {"a hand-edited coefficients file without its manifest",
       [](S* s, S* c, const fs::path& d) { EditedCoefficients(*s, *c, d, "B_Bx", "-60"); },
       "apply --coefficients cal/coefficients.yaml --data data/stand.csv --out simout.csv", kExitUsage,
       {"cal/coefficients.yaml", "values_sha256", "changed after incal wrote it", "--force"}},
      {"YAML alias bomb in a coefficients file",
       [](S*, S*, const fs::path& d) { test::WriteFile((d / "bomb.yaml").string(), AliasBomb()); },
       "apply --coefficients bomb.yaml --data data/stand.csv --out simout.csv", kExitUsage, {"bomb.yaml:", "alias bomb"}},
      // export (docs/export.md)
      {"export: an unknown format", Refitted([](CoefficientsFile*) {}), "export edited.yaml --format jsn", kExitUsage,
       {"--format: unknown export format 'jsn'", "did you mean 'json'"}},
      {"export: coefficients of a fit that did not converge",
       Refitted([](CoefficientsFile* c) { c->status = "not_converged"; }), "export edited.yaml --format json",
       kExitUsage, {"edited.yaml: status", "'not_converged'", "--force"}},
      {"export: coefficients from another incal version",
       Refitted([](CoefficientsFile* c) { c->incal_version = "0.1.0"; }), "export edited.yaml --format json",
       kExitUsage, {"edited.yaml: incal_version: written by incal 0.1.0", "--force"}},
      {"export: a model plugin that is not installed",
       Refitted([](CoefficientsFile* c) { c->model_plugin = "cubic-spline"; }), "export edited.yaml --format csv",
       kExitUsage, {"edited.yaml: model.plugin", "cubic-spline"}},
      {"export: a model without the normal form (a plugin built for interface 2.0)",
       Refitted([](CoefficientsFile* c) {
         c->model_plugin = "test-abi-2-0";
         c->triads = {"gravity"};
         c->parameters.resize(6);
       }),
       "export edited.yaml --format json --plugin-path '" INCAL_TEST_PLUGIN_DIR "'", kExitUsage,
       {"model 'test-abi-2-0' cannot state its correction in the normal form", "cannot be exported"}},
      {"export: a model ArduPilot's form cannot express", Refitted([](CoefficientsFile*) {}),
       "export edited.yaml --format ardupilot", kExitUsage,
       {"not expressible in ArduPilot's form", "not symmetric", "--approximate"}},
      {"export: the fit's stations missing", Refitted([](CoefficientsFile*) {}),
       "export edited.yaml --format c --data gone.csv --out c", kExitUsage,
       {"gone.csv: the fit's stations (--data) are not there"}},
      {"dataset.static without a time column", none, "FIT --set dataset.static=true", kExitData,
       {"stand.csv", "dataset.static needs a time column 't'"}},
      {"dataset.static: unknown samples", none, "FIT --set dataset.static.samples=some", kExitUsage,
       {"dataset.static.samples", "means"}},
      {"dataset.static: unknown key", none, "FIT --set dataset.static.windows=2", kExitUsage,
       {"dataset.static.windows", "did you mean 'window_s'"}},
      {"dip sigma with the reference objective", none, "FIT --set objective.sigma.dip_deg=0.1", kExitUsage,
       {"objective.sigma.dip_deg", "only the invariant objective"}},
      {"stepwise with the invariant objective", none, "FIT --set objective.kind=invariant --set strategy=stepwise",
       kExitUsage, {"strategy", "invariant objective"}},
      {"reference objective without stand angles",
       [](S* s, S*, const fs::path&) { *s = Replace(*s, "station,inc,tf,azi,", "station,i,t_f,a,"); }, "FIT", kExitData,
       {"stand.csv", "needs stand angles", "objective.kind: invariant"}},
      {"unknown key", [](S*, S* c, const fs::path&) { *c += "solvr: {plugin: gauss-newton}\n"; }, "FIT", kExitUsage,
       {"fit.yaml", "solvr", "did you mean 'solver'"}},
      {"unknown solver option", [](S*, S* c, const fs::path&) {
         Rewrite(c, "solver: \\{plugin: gauss-newton\\}", "solver: {plugin: gauss-newton, options: {max_iteratons: 3}}");
       }, "FIT", kExitUsage, {"solver.options.max_iteratons", "did you mean 'max_iterations'"}},
      {"wrong type (list for text)", [](S*, S* c, const fs::path&) { *c += "strategy: [joint]\n"; }, "FIT", kExitUsage,
       {"fit.yaml", "strategy", "expected a text value"}},
      {"wrong type (text for number)", [](S*, S* c, const fs::path&) { Rewrite(c, "every: 5", "every: five"); }, "FIT",
       kExitUsage, {"evaluation.holdout.every", "expected a whole number"}},
      {"bad holdout word", none, "FIT --set evaluation.holdout=nothing", kExitUsage, {"evaluation.holdout", "none"}},
      {"unknown model plugin", [](S*, S* c, const fs::path&) { Rewrite(c, "plugin: linear21", "plugin: linear22"); },
       "FIT", kExitUsage, {"model.plugin", "unknown model plugin 'linear22'", "did you mean 'linear21'"}},
      {"a solver option under its old and its new name", [](S*, S* c, const fs::path&) {
         Rewrite(c, "solver: \\{plugin: gauss-newton\\}",
                 "solver: {plugin: ceres-lm, options: {parameter_tolerance: 1e-9, step_tolerance: 1e-9}}");
       }, "FIT", kExitUsage, {"fit.yaml", "solver.options.parameter_tolerance and .step_tolerance", "keep step_tolerance"}},
      {"unknown solver plugin", none, "FIT --set solver.plugin=gauss-newtn", kExitUsage,
       {"unknown solver plugin 'gauss-newtn'"}},
      {"unknown plugin option", none, "FIT --set model.options.rotaton=exact", kExitUsage,
       {"model.options.rotaton", "did you mean 'rotation'"}},
      {"option of another plugin", none, "FIT --set model.options.rotation=exact --set model.plugin=full-matrix",
       kExitUsage, {"model.options.rotation", "full-matrix", "--set model.options={}"}},
      {"bounds for a solver without them", none, "FIT --set 'solver.bounds={Qr4: [-0.01, 0.01]}'", kExitUsage,
       {"solver.bounds", "gauss-newton", "does not support bounds"}},
      {"bounds on an unknown coefficient", none, "FIT --set solver.plugin=ceres-lm --set 'solver.bounds={Qr7: [-0.01, 0.01]}'",
       kExitUsage, {"solver.bounds.Qr7", "did you mean 'Qr4'"}},
      {"bounds reversed", none, "FIT --set solver.plugin=ipopt --set 'solver.bounds={Qr4: [0.01, -0.01]}'", kExitUsage,
       {"solver.bounds.Qr4", "lower <= upper"}},
      {"unknown loss", none, "FIT --set objective.loss.kind=hubre", kExitUsage,
       {"objective.loss.kind", "did you mean 'huber'"}},
      {"every coefficient fixed (gauss-newton)", none, "FIT --set 'model.fixed=[gravity, magnetic, alignment]'",
       kExitUsage, {"model.fixed", "nothing is left to fit"}},
      {"every coefficient fixed (ceres-lm)", none,
       "FIT --set solver.plugin=ceres-lm --set 'model.fixed=[gravity, magnetic, alignment]'", kExitUsage,
       {"model.fixed", "nothing is left to fit"}},
      // Plugins: one whose initialisation crashes killed `incal fit` (only `incal plugins` probed in a
      // child); one for another architecture gave the loader's "No such file or directory".
      {"a plugin whose initialisation crashes (fit)", none,
       "FIT --plugin-path '" INCAL_CRASH_PLUGIN_DIR "' --set model.plugin=crash", kExitPlugin,
       {"incal_model_crash.so", "crashed the loader with signal"}},
      {"a plugin whose initialisation crashes (batch)",
       [](S*, S* c, const fs::path& d) {
         Rewrite(c, "plugin: linear21", "plugin: crash");
         test::WriteFile((d / "batch.yaml").string(), "base: fit.yaml\ndatasets: {list: [data/stand.csv]}\n");
       },
       "batch batch.yaml --plugin-path '" INCAL_CRASH_PLUGIN_DIR "' --out simout", kExitNotConverged,
       {"incal_model_crash.so", "crashed the loader with signal"}},
      {"a plugin built for another architecture",
       [](S*, S*, const fs::path& d) { OtherArchitecturePlugin(d / "arm", "incal_model_armed.so"); },
       "FIT --plugin-path arm --set model.plugin=armed", kExitPlugin,
       {"incal_model_armed.so", "built for another architecture"}},
      // Outputs: a refused run leaves nothing behind, not even a lock file.
      {"output.dir: /", [](S*, S* c, const fs::path&) { Rewrite(c, "dir: out", "dir: /"); }, "FIT", kExitOutput,
       {"/: cannot be an output"}},
      {"an output folder holding another program's files",
       [](S*, S* c, const fs::path& d) {
         fs::create_directories(d / "theirs");
         test::WriteFile((d / "theirs/notes.txt").string(), "mine\n");
         Rewrite(c, "dir: out", "dir: theirs");
       },
       "FIT", kExitOutput, {"theirs", "holds files incal did not write (notes.txt)"}},
      // Simulation
      {"seed beyond 64 bits", none, "simulate sim.yaml --out simout --seed 123456789012345678901234567890", kExitUsage,
       {"--seed", "out of range"}},
      {"simulation too large", none, "simulate sim.yaml --out simout --set schedule.repeat=1000000", kExitUsage,
       {"schedule", "would make", "limit"}},
      // A true scale of 0 cannot be inverted: the simulator wrote readings of inf and nan, exit 0.
      {"a simulated truth the model cannot invert", none, "simulate sim.yaml --out simout --set 'truth.values={K_Gx: 0}'",
       kExitUsage, {"sim.yaml", "truth", "cannot invert", "gravity"}},
      // Certificate: the tool code (tc.yaml beside the config) and what it is judged on.
      {"a tool code with an unknown term", certify("ABX: {sigma: 0.004}\n  XBZ: {sigma: 1}"), "FIT", kExitUsage,
       {"tc.yaml", "terms.XBZ", "not a sensor term"}},
      {"a tool code with a negative magnitude", certify("ABX: {sigma: -0.004}"), "FIT", kExitUsage,
       {"tc.yaml", "terms.ABX.sigma", "must be > 0"}},
      {"a tool code term without its magnitude", certify("ABX: {unit: m/s2}"), "FIT", kExitUsage,
       {"tc.yaml", "terms.ABX.sigma", "missing"}},
      {"a tool code term in another unit", certify("MBX: {sigma: 0.07, unit: uT}"), "FIT", kExitUsage,
       {"tc.yaml", "terms.MBX.unit", "nT"}},
      {"a tool code for a triad the dataset lacks",
       [certify](S* st, S* c, const fs::path& d) {
         certify("ABX: {sigma: 0.004}\n  MBX: {sigma: 70}")(st, c, d);
         *st = Replace(*st, ",[^,\n]*,[^,\n]*,[^,\n]*\n", "\n");  // bx, by, bz dropped
       },
       "FIT", kExitUsage, {"certificate.toolcode", "tc.yaml", "magnetometer terms", "no magnetometer"}},
      {"a certificate without validation stations",
       [certify](S* st, S* c, const fs::path& d) {
         certify("ABX: {sigma: 0.004}")(st, c, d);
         Rewrite(c, "holdout: \\{every: 5\\}", "holdout: none");
       },
       "FIT", kExitUsage, {"fit.yaml", "evaluation.holdout", "validation"}},
      {"a certificate judged on no stations (validation kind none)",
       [](S*, S* c, const fs::path& d) {
         test::WriteFile((d / "tc.yaml").string(), "name: t\nterms:\n  ABX: {sigma: 0.004}\n");
         *c += "certificate: {toolcode: tc.yaml, validation: none}\n";
       },
       "FIT", kExitUsage, {"fit.yaml", "certificate.validation", "no station"}},
      {"a certificate section without its tool code", [](S*, S* c, const fs::path&) { *c += "certificate: {bound: 0.9}\n"; },
       "FIT", kExitUsage, {"fit.yaml", "certificate.toolcode", "missing"}},
  };
}

// The writers' lock files below `dir`.
std::set<std::string> LockFiles(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().find(".incal-lock") != std::string::npos) out.insert(e.path().string());
  return out;
}

// dir/sim.yaml and the stand it simulates, dir/data/stand.csv.
void SimulateStand(const test::TempDir& dir, int seed) {
  test::WriteFile(dir / "sim.yaml", "output: {dir: data, file: stand.csv}\nseed: " + std::to_string(seed) +
                                        "\nreference: {gravity: 1.0, field_nT: 50000.0, dip_deg: 60.0}\n"
                                        "model: {plugin: linear21}\n");
  ASSERT_EQ(test::RunIncal("simulate sim.yaml", dir.path().string()).exit_code, 0);
}

class BadInput : public testing::TestWithParam<size_t> {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir("catalogue");
    SimulateStand(*dir_, 5);
    stand_ = test::ReadFile(*dir_ / "data/stand.csv");
  }
  static void TearDownTestSuite() { delete dir_; }
  static test::TempDir* dir_;
  static std::string stand_;
};
test::TempDir* BadInput::dir_ = nullptr;
std::string BadInput::stand_;

TEST_P(BadInput, GivesItsExitCodeNamesThePlaceAndWritesNothing) {
  const Case c = Catalogue()[GetParam()];
  test::TempDir dir("case");
  fs::create_directories(dir.path() / "data");
  fs::copy_file(*dir_ / "sim.yaml", dir / "sim.yaml");
  std::string stand = stand_, config = kFitConfig;
  c.edit(&stand, &config, dir.path());
  test::WriteFile(dir / "data/stand.csv", stand);
  test::WriteFile(dir / "fit.yaml", config);
  const std::string command = c.command.rfind("FIT", 0) == 0 ? "fit fit.yaml" + c.command.substr(3) : c.command;
  const std::set<std::string> locks_before = LockFiles(dir.path());
  const test::CommandResult r = test::RunIncal(command, dir.path().string());
  EXPECT_EQ(r.exit_code, c.exit_code) << c.name << "\n" << r.output;
  for (const auto& f : c.fragments)
    EXPECT_NE(r.output.find(f), std::string::npos) << c.name << ": missing '" << f << "' in:\n" << r.output;
  EXPECT_EQ(r.output.find("internal error"), std::string::npos) << c.name << "\n" << r.output;
  if (c.exit_code >= kExitUsage) {  // nothing written: no lock file either
    EXPECT_EQ(LockFiles(dir.path()), locks_before) << c.name;
    EXPECT_FALSE(fs::exists("/..incal-lock")) << c.name;
  }
  if (c.exit_code != kExitNotConverged) {  // exit 1 writes outputs that say so
    EXPECT_FALSE(fs::exists(dir.path() / "out")) << c.name << ": outputs appeared";
    EXPECT_FALSE(fs::exists(dir.path() / "simout")) << c.name << ": outputs appeared";
    EXPECT_FALSE(fs::exists(dir.path() / "simout.csv")) << c.name << ": outputs appeared";
  }
}

INSTANTIATE_TEST_SUITE_P(Catalogue, BadInput, testing::Range<size_t>(0, Catalogue().size()),
                         [](const testing::TestParamInfo<size_t>& info) {
                           const std::string name = Catalogue()[info.param].name;
                           std::string n;
                           for (char ch : name) n += std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
                           return n;
                         });

// The same bad station with a robust loss is no failure: the loss
// down-weights it, and the outputs say so.
TEST(BadInputOutputs, ABadStationWithARobustLossIsReportedAsDownWeighted) {
  test::TempDir dir("down-weighted");
  SimulateStand(dir, 5);
  test::WriteFile(dir / "data/stand.csv", ReplaceField(test::ReadFile(dir / "data/stand.csv"), 8, 2, "280"));
  test::WriteFile(dir / "fit.yaml", kFitConfig);
  const test::CommandResult r = test::RunIncal("fit fit.yaml --set objective.loss.kind=cauchy", dir.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("down-weighted by the robust loss, beyond 25 noise sigmas (2): S0007"), std::string::npos)
      << r.output;
  const std::string report = test::ReadFile(dir / "out/report.json");
  const size_t at = report.find("\"down_weighted\": [");
  ASSERT_NE(at, std::string::npos) << report;
  EXPECT_NE(report.find("\"station\": \"S0007\"", at), std::string::npos);
}

TEST(BadInputOutputs, QuotedAndOddStationNamesGiveValidJsonAndCsv) {
  test::TempDir dir("names");
  SimulateStand(dir, 6);
  std::string stand = test::ReadFile(dir / "data/stand.csv");
  stand = ReplaceField(stand, 2, 0, "\"S1, \"\"top\"\" \xc3\xa9\"");  // comma, quotes, UTF-8
  test::WriteFile(dir / "data/stand.csv", stand);
  test::WriteFile(dir / "fit.yaml", kFitConfig);
  const test::CommandResult r = test::RunIncal("fit fit.yaml --quiet", dir.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string csv = test::ReadFile(dir / "out/stations.csv");
  EXPECT_NE(csv.find("\n\"S1, \"\"top\"\" \xc3\xa9\","), std::string::npos) << csv.substr(0, 400);
  // The written CSV reads back with the same name (apply parses it as data).
  EXPECT_EQ(Line(csv, 2).rfind("\"S1, ", 0), 0u);
}

}  // namespace
}  // namespace incal
