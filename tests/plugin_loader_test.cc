// The loader opens only the plugins asked for, refuses broken ones with
// clear messages (wrong ABI, no entry, NULL table entries, truncated file,
// name unlike its file), survives one that crashes when opened, and
// reports a plugin file found in two directories.
#include <cstddef>
#include <filesystem>
#include <set>

#include <gtest/gtest.h>

#include "base/errors.h"
#include "plugin_host/plugin_options.h"
#include "plugin_host/plugin_registry.h"
#include "test_support.h"

namespace incal {
namespace {

namespace fs = std::filesystem;
const std::string kBadDir = INCAL_BAD_PLUGIN_DIR;
const std::string kCrashDir = INCAL_CRASH_PLUGIN_DIR;
const std::string kBuildDir = INCAL_BUILD_PLUGIN_DIR;

std::string Reason(const std::string& path) {
  LoadedPlugin p;
  std::string reason;
  EXPECT_FALSE(LoadPluginFile(path, &p, &reason)) << path;
  return reason;
}

TEST(PluginLoader, RefusesWrongAbiVersionNamingBothVersions) {
  const std::string reason = Reason(kBadDir + "/incal_model_badabi.so");
  EXPECT_NE(reason.find("version 999"), std::string::npos) << reason;
  EXPECT_NE(reason.find("version " + std::to_string(INCAL_PLUGIN_ABI_VERSION)), std::string::npos) << reason;
}

TEST(PluginLoader, RefusesLibraryWithoutEntrySymbol) {
  const std::string reason = Reason(kBadDir + "/incal_model_noentry.so");
  EXPECT_NE(reason.find("incal_plugin_entry"), std::string::npos) << reason;
}

TEST(PluginLoader, RefusesNullFunctionTableEntriesNamingThem) {
  const std::string reason = Reason(kBadDir + "/incal_model_nullentry.so");
  EXPECT_NE(reason.find("NULL"), std::string::npos) << reason;
  EXPECT_NE(reason.find("nominal, evaluate"), std::string::npos) << reason;
}

TEST(PluginLoader, RefusesTruncatedLibraryWithoutOpeningIt) {
  test::TempDir dir("truncated");
  const std::string path = dir / "incal_model_linear21.so";
  fs::copy_file(kBuildDir + "/incal_model_linear21.so", path);
  fs::resize_file(path, fs::file_size(path) / 2);
  const std::string reason = Reason(path);
  EXPECT_NE(reason.find("truncated"), std::string::npos) << reason;
}

TEST(PluginLoader, RefusesDeclaredNameUnlikeFileName) {
  test::TempDir dir("renamed");
  fs::copy_file(kBuildDir + "/incal_model_linear21.so", dir / "incal_model_linear99.so");
  const std::string reason = Reason(dir / "incal_model_linear99.so");
  EXPECT_NE(reason.find("declares model 'linear21'"), std::string::npos) << reason;
  EXPECT_NE(reason.find("incal_model_linear21.so"), std::string::npos) << reason;
}

TEST(PluginLoader, OpensNothingUntilAskedThenOnlyWhatIsAsked) {
  PluginRegistry reg({kBadDir, kBuildDir});
  EXPECT_TRUE(reg.Opened().empty());
  EXPECT_TRUE(reg.Broken().empty());  // the broken libraries were never opened
  EXPECT_NO_THROW(reg.Find(INCAL_PLUGIN_MODEL, "linear21"));
  ASSERT_EQ(reg.Opened().size(), 1u);
  EXPECT_EQ(reg.Opened()[0], kBuildDir + "/incal_model_linear21.so");
  // Asking for a broken one by name is a plugin load error with its reason.
  try {
    reg.Find(INCAL_PLUGIN_MODEL, "badabi", "model.plugin");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), kExitPlugin);
    EXPECT_NE(std::string(e.what()).find("incal_model_badabi.so"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("version 999"), std::string::npos) << e.what();
  }
  try {
    reg.Find(INCAL_PLUGIN_MODEL, "linear22", "model.plugin");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), kExitUsage);
    EXPECT_NE(std::string(e.what()).find("did you mean 'linear21'"), std::string::npos) << e.what();
  }
}

TEST(PluginLoader, FitWithLinear21AndGaussNewtonOpensExactlyThoseTwo) {
  PluginRegistry reg({kBadDir, kCrashDir, kBuildDir});
  SimulationConfig sim = test::StandConfig("linear21", {}, 3);
  const Simulation s = Simulate(sim, reg);
  FitConfig config = test::FitConfigFor(sim);
  Fit(config, reg, std::make_shared<Dataset>(s.data));
  const std::vector<std::string> expected = {kBuildDir + "/incal_model_linear21.so",
                                             kBuildDir + "/incal_solver_gauss-newton.so"};
  EXPECT_EQ(reg.Opened(), expected);
}

TEST(PluginLoader, CommandOpensNoOtherPluginLibrary) {
  // The dynamic loader's own trace (LD_DEBUG=files) lists every library the
  // process opens: a fit must not bring in ceres, ipopt or other plugins.
  test::TempDir dir("opened");
  const test::CommandResult r = test::RunIncal("fit '" INCAL_SOURCE_DIR "/configs/fit.yaml' --quiet --out '" +
                                               dir.path().string() + "'", ".", "LD_DEBUG=files");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::set<std::string> plugins;
  for (size_t at = 0; (at = r.output.find("file=", at)) != std::string::npos; ++at) {
    const std::string name = r.output.substr(at + 5, r.output.find_first_of(" \t\n", at) - at - 5);
    if (name.find("/incal_") != std::string::npos) plugins.insert(name);
    EXPECT_EQ(name.find("ceres"), std::string::npos) << name;
    EXPECT_EQ(name.find("ipopt"), std::string::npos) << name;
  }
  EXPECT_EQ(plugins.size(), 2u) << r.output.substr(0, 4000);
  EXPECT_NE(r.output.find("incal_model_linear21.so"), std::string::npos);
  EXPECT_NE(r.output.find("incal_solver_gauss-newton.so"), std::string::npos);
}

TEST(PluginLoader, SameFileInTwoDirectoriesWarnsWithBothAndFirstWins) {
  test::TempDir dir("dup");
  fs::copy_file(kBuildDir + "/incal_model_linear21.so", dir / "incal_model_linear21.so");
  PluginRegistry reg({dir.path().string(), kBuildDir});
  ASSERT_EQ(reg.Warnings().size(), 1u);
  EXPECT_NE(reg.Warnings()[0].find(dir / "incal_model_linear21.so"), std::string::npos) << reg.Warnings()[0];
  EXPECT_NE(reg.Warnings()[0].find(kBuildDir + "/incal_model_linear21.so"), std::string::npos);
  EXPECT_EQ(reg.Find(INCAL_PLUGIN_MODEL, "linear21").path, dir / "incal_model_linear21.so");
}

TEST(PluginLoader, PluginsCommandReportsRefusedAndCrashingLibrariesAndExitsFour) {
  const test::CommandResult r =
      test::RunIncal("plugins --plugin-path '" + kBadDir + "' --plugin-path '" + kCrashDir + "'");
  EXPECT_EQ(r.exit_code, kExitPlugin) << r.output;
  EXPECT_NE(r.output.find("refused " + kBadDir + "/incal_model_badabi.so"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("refused " + kBadDir + "/incal_model_nullentry.so"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("refused " + kCrashDir + "/incal_model_crash.so: crashed the loader with signal"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("linear21"), std::string::npos) << r.output;
  const test::CommandResult ok = test::RunIncal("plugins --json");
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_NE(ok.output.find("\"name\": \"gauss-newton\""), std::string::npos) << ok.output;
}

TEST(PluginLoader, BuildTreeIncalSearchesOnlyTheBuildTree) {
  const test::CommandResult r = test::RunIncal("plugins --json", ".", "INCAL_PLUGIN_PATH=");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const size_t at = r.output.find("\"search_path\"");
  ASSERT_NE(at, std::string::npos);
  const std::string paths = r.output.substr(at);
  EXPECT_NE(paths.find(fs::weakly_canonical(kBuildDir).string()), std::string::npos) << paths;
  EXPECT_EQ(paths.find(','), std::string::npos) << "more than one directory: " << paths;
}

// renamed_options came within ABI version 2: a description that ends
// before it still loads (with no renames read), and renames must map an
// undeclared key to a declared one.
TEST(PluginLoader, DescriptionsFromBeforeRenamedOptionsLoadAndRenamesAreChecked) {
  incal_plugin p = *test::BuildPlugins().Find(INCAL_PLUGIN_SOLVER, "gauss-newton").plugin;
  ASSERT_EQ(ValidatePluginDescription(p), "");
  const char* const renames[] = {"old_name", "max_iterations", nullptr};
  p.renamed_options = renames;
  EXPECT_EQ(ValidatePluginDescription(p), "");
  EXPECT_EQ(RenamedOptions(p), renames);
  p.struct_size = static_cast<uint32_t>(offsetof(incal_plugin, renamed_options));
  EXPECT_EQ(ValidatePluginDescription(p), "");
  EXPECT_EQ(RenamedOptions(p), nullptr);
  p.struct_size = 12;
  EXPECT_NE(ValidatePluginDescription(p).find("12 bytes"), std::string::npos);
  p.struct_size = sizeof(incal_plugin);
  const char* const to_nothing[] = {"old_name", nullptr};
  const char* const still_declared[] = {"max_iterations", "verbose", nullptr};
  const char* const to_undeclared[] = {"old_name", "new_name", nullptr};
  for (const auto& [table, message] : std::vector<std::pair<const char* const*, std::string>>{
           {to_nothing, "to nothing"},
           {still_declared, "still declares"},
           {to_undeclared, "'new_name', which is not in option_names"}}) {
    p.renamed_options = table;
    EXPECT_NE(ValidatePluginDescription(p).find(message), std::string::npos) << ValidatePluginDescription(p);
  }
}

}  // namespace
}  // namespace incal
