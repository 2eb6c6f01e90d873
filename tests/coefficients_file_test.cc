// coefficients.yaml is written without yaml-cpp's emitter when every string
// is plain: the text is the emitter's to the byte, for every section and
// value kind, and whatever needs quoting still goes through the emitter.
#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "outputs/coefficients_file.h"
#include "outputs/fit_outputs.h"
#include "test_support.h"

namespace incal {
namespace {

CoefficientsFile Example() {
  CoefficientsFile c;
  c.incal_version = "0.2.0";
  c.status = "converged";
  c.model_plugin = "linear21";
  c.reference = ReferenceField{};
  c.parameters = {{"K_Gx", 5.00007408320996e-05, 5.017941748461071e-11, "scale", "g per raw unit"},
                  {"B_Bx", -106.24400018363487, std::nullopt, "bias", "nT"},
                  {"Qr6", 0.0017652268419460827, 2.57995593757478e-06, "angle", "rad"},
                  {"c2", 1e-300, 3.0, "", ""}};
  return c;
}

TEST(CoefficientsFile, WrittenAsTheEmitterWritesIt) {
  std::vector<CoefficientsFile> files;
  files.push_back(Example());
  CoefficientsFile full = Example();
  full.tool.serial = "MWD-1234";
  full.tool.stand = "Stand 2";
  full.tool.date = "2026-12-14";
  full.model_options = {{"order", "3"}, {"cross_terms", "false_x"}};
  full.constants = {{"raw_norm_g", 20000.5}, {"raw_norm_b", 1.0 / 3.0}};
  full.temperature.order = 2;
  full.temperature.reference_c = 25.5;
  full.triads = {"gravity"};
  full.axes = AxisMap::FromEntries({"y", "z", "x"}, "t");
  full.columns = {{"gx", "Ax"}, {"bz", "mag_z"}};
  full.min_inclination_deg = 2.5;
  full.reference.declination_deg = -3.25;
  files.push_back(full);
  full.axes = AxisMap::FromEntries({"-y", "x", "z"}, "t");  // a sign: through the emitter
  files.push_back(full);
  // Numbers of every magnitude and sign.
  std::mt19937_64 rng(5);
  CoefficientsFile numbers = Example();
  for (int i = 0; i < 400; ++i) {
    const double v = std::ldexp(std::uniform_real_distribution<double>(-1, 1)(rng), static_cast<int>(rng() % 200) - 100);
    numbers.parameters.push_back({"p" + std::to_string(i), v, std::fabs(v) * 1e-3, "other", "1"});
  }
  numbers.parameters.push_back({"zero", 0.0, -0.0, "other", ""});
  numbers.parameters.push_back({"whole", 123456789.0, 1e22, "other", ""});
  files.push_back(numbers);
  for (size_t k = 0; k < files.size(); ++k) {
    const CoefficientsFile& c = files[k];
    EXPECT_EQ(c.ToYaml(), c.ToYamlByEmitter());
    EXPECT_EQ(c.ToYamlWithoutEmitter().has_value(), k != 2) << "file " << k;  // the third has a signed axis
    // And it reads back as it was written.
    const CoefficientsFile back = CoefficientsFile::FromYaml(YAML::Load(c.ToYaml()), "(test)");
    ASSERT_EQ(back.parameters.size(), c.parameters.size());
    for (size_t i = 0; i < c.parameters.size(); ++i) EXPECT_EQ(back.parameters[i].value, c.parameters[i].value);
    // What it reads is what was written: its checksum holds.
    EXPECT_FALSE(back.EditedAfterWriting()) << "file " << k;
    EXPECT_EQ(back.ToYaml(), c.ToYaml()) << "file " << k;
  }
}

// The file carries the SHA-256 of its values, so an edit is seen even
// without the set's manifest (a hand-edited copy was applied with exit 0).
TEST(CoefficientsFile, AnEditedValueIsSeenByItsChecksum) {
  const std::string text = Example().ToYaml();
  auto read = [](const std::string& t) { return CoefficientsFile::FromYaml(YAML::Load(t), "(test)"); };
  EXPECT_FALSE(read(text).EditedAfterWriting());
  EXPECT_FALSE(read("# a comment added by hand\n" + text).EditedAfterWriting()) << "a comment is no value";
  std::string edited = text;
  edited.replace(edited.find("-106.24400018363487"), 19, "-106.24400018363488");
  EXPECT_TRUE(read(edited).EditedAfterWriting());
  std::string unit = text;
  unit.replace(unit.find("unit: nT"), 8, "unit: uT");
  EXPECT_TRUE(read(unit).EditedAfterWriting());
  const std::string without = text.substr(0, text.find("values_sha256:"));
  EXPECT_TRUE(read(without).EditedAfterWriting()) << "format 3 without its checksum";
  std::string v2 = without;
  v2.replace(v2.find("format_version: 3"), 17, "format_version: 2");
  EXPECT_FALSE(read(v2).EditedAfterWriting()) << "an older file has none to check";
}

// A fit's own file, of every model, is written directly.
TEST(CoefficientsFile, EveryModelsFitIsWrittenWithoutTheEmitter) {
  test::TempDir dir("coefficients-direct");
  for (const LoadedPlugin* model : test::BuildPlugins().List(INCAL_PLUGIN_MODEL)) {
    SimulationConfig sc = test::StandConfig(model->plugin->name, {}, 4);
    sc.output_dir = dir / model->plugin->name;
    WriteSimulation(sc, Simulate(sc, test::BuildPlugins()));
    FitConfig fc = test::FitConfigFor(sc);
    fc.dataset.path = sc.output_dir + "/stand.csv";
    const CoefficientsFile c = ToCoefficientsFile(Fit(fc, test::BuildPlugins()));
    const std::optional<std::string> direct = c.ToYamlWithoutEmitter();
    ASSERT_TRUE(direct.has_value()) << model->plugin->name;
    EXPECT_EQ(*direct, c.ToYamlByEmitter()) << model->plugin->name;
  }
}

TEST(CoefficientsFile, StringsThatNeedQuotesGoThroughTheEmitter) {
  for (const std::string odd : {"a: b", "x #y", "-y", "true", "null", "~", "yes", "", " lead", "trail ", "[x]",
                                "{a}", "a,b", "quote\"d", "it's", "*ref", "&anchor", "!tag", "%x", "@x", "`x",
                                "multi\nline", "tab\there", "ünït", "123", "1.5e3", "0x1F", ".inf", "1:2", "y", "n", "Y", "N",
                                "x", "z", "On", "NO", "Null"}) {
    for (int where = 0; where < 4; ++where) {
      CoefficientsFile c = Example();
      if (where == 0) c.tool.serial = odd;
      if (where == 1) c.parameters[0].unit = odd;
      if (where == 2) c.model_options = {{"k", odd}};
      if (where == 3 && !odd.empty()) c.columns = {{"gx", odd}};
      const std::string text = c.ToYaml();
      EXPECT_EQ(text, c.ToYamlByEmitter()) << "'" << odd << "' at " << where;
      const YAML::Node root = YAML::Load(text);
      if (!odd.empty() && where == 0) {
        EXPECT_EQ(root["tool"]["serial"].as<std::string>(), odd);
      }
      if (!odd.empty() && where == 1) {
        EXPECT_EQ(root["parameters"][0]["unit"].as<std::string>(), odd);
      }
    }
  }
  CoefficientsFile c = Example();
  c.parameters[1].value = std::numeric_limits<double>::quiet_NaN();
  c.parameters[2].sigma = std::numeric_limits<double>::infinity();
  EXPECT_EQ(c.ToYaml(), c.ToYamlByEmitter());
}

}  // namespace
}  // namespace incal
