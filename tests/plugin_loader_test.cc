// The loader refuses broken plugins with clear messages, and reports
// duplicate names with both files.
#include <gtest/gtest.h>

#include <filesystem>

#include "incal/errors.h"
#include "incal/plugin_registry.h"
#include "test_support.h"

namespace incal {
namespace {

const std::string kBadDir = INCAL_BAD_PLUGIN_DIR;

TEST(PluginLoader, RefusesWrongAbiVersionNamingBothVersions) {
  LoadedPlugin p;
  std::string reason;
  EXPECT_FALSE(LoadPluginFile(kBadDir + "/incal_model_badabi.so", &p, &reason));
  EXPECT_NE(reason.find("version 999"), std::string::npos) << reason;
  EXPECT_NE(reason.find("version " + std::to_string(INCAL_PLUGIN_ABI_VERSION)), std::string::npos) << reason;
}

TEST(PluginLoader, RefusesLibraryWithoutEntrySymbol) {
  LoadedPlugin p;
  std::string reason;
  EXPECT_FALSE(LoadPluginFile(kBadDir + "/incal_model_noentry.so", &p, &reason));
  EXPECT_NE(reason.find("incal_plugin_entry"), std::string::npos) << reason;
}

TEST(PluginLoader, RegistryListsRefusedLibrariesAndStillLoadsGoodOnes) {
  PluginRegistry reg({kBadDir, INCAL_BUILD_PLUGIN_DIR});
  EXPECT_EQ(reg.Broken().size(), 2u);
  EXPECT_NO_THROW(reg.Find(INCAL_PLUGIN_MODEL, "linear21"));
  // Asking for the broken one by name is a plugin load error, not a typo.
  try {
    reg.Find(INCAL_PLUGIN_MODEL, "badabi", "model.plugin");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), kExitPlugin);
    EXPECT_NE(std::string(e.what()).find("incal_model_badabi.so"), std::string::npos) << e.what();
  }
  try {
    reg.Find(INCAL_PLUGIN_MODEL, "linear22", "model.plugin");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), kExitUsage);
    EXPECT_NE(std::string(e.what()).find("did you mean 'linear21'"), std::string::npos) << e.what();
  }
}

TEST(PluginLoader, DuplicateNamesReportBothFilesAndFirstWins) {
  test::TempDir dir("dup");
  std::filesystem::copy_file(std::string(INCAL_BUILD_PLUGIN_DIR) + "/incal_model_linear21.so",
                             dir / "incal_model_linear21_copy.so");
  PluginRegistry reg({dir.path().string(), INCAL_BUILD_PLUGIN_DIR});
  ASSERT_EQ(reg.Warnings().size(), 1u);
  EXPECT_NE(reg.Warnings()[0].find("incal_model_linear21_copy.so"), std::string::npos);
  EXPECT_NE(reg.Warnings()[0].find(std::string(INCAL_BUILD_PLUGIN_DIR) + "/incal_model_linear21.so"),
            std::string::npos);
  EXPECT_NE(reg.Find(INCAL_PLUGIN_MODEL, "linear21").path.find("_copy"), std::string::npos);
}

TEST(PluginLoader, PluginsCommandExitsFourOnRefusedLibraries) {
  const test::CommandResult r = test::RunIncal("plugins --plugin-path '" + kBadDir + "'");
  EXPECT_EQ(r.exit_code, kExitPlugin) << r.output;
  EXPECT_NE(r.output.find("refused " + kBadDir + "/incal_model_badabi.so"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("linear21"), std::string::npos) << r.output;
  const test::CommandResult ok = test::RunIncal("plugins --json");
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_NE(ok.output.find("\"name\": \"gauss-newton\""), std::string::npos) << ok.output;
}

}  // namespace
}  // namespace incal
