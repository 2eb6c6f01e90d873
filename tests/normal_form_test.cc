// The normal form (plugin_abi.h, docs/export.md) against each model's own
// evaluation: for every shipped model, every polynomial order and matrix
// form, both rotations and temperature terms, with simulated (random)
// coefficients perturbed at random, the normal form must reproduce the
// model's corrected vectors to 1e-13 relative on every station.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "base/errors.h"
#include "jobs/simulate.h"
#include "plugin_host/normal_form.h"
#include "test_support.h"

namespace incal {
namespace {

struct FormCase {
  std::string plugin;
  OptionList options;
  int temperature_order;
};

std::vector<FormCase> AllFormCases() {
  std::vector<FormCase> c;
  for (int t : {0, 1, 2}) {
    c.push_back({"linear21", {}, t});
    c.push_back({"linear21", {{"rotation", "exact"}}, t});
    c.push_back({"full-matrix", {}, t});
    for (int order = 1; order <= 5; ++order) {
      c.push_back({"polynomial", {{"order", std::to_string(order)}}, t});
      c.push_back({"polynomial", {{"order", std::to_string(order)}, {"matrix", "full"}}, t});
    }
    c.push_back({"polynomial", {{"order", "3"}, {"rotation", "exact"}}, t});
  }
  return c;
}

std::string Label(const FormCase& c) {
  std::string s = c.plugin;
  for (const auto& o : c.options) s += " " + o.first + "=" + o.second;
  return s + " temperature order " + std::to_string(c.temperature_order);
}

double RelativeDifference(const double* a, const double* b) {
  const double d = std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
  return d / std::hypot(b[0], b[1], b[2]);
}

TEST(NormalForm, EveryShippedModelStatesIt) {
  for (const LoadedPlugin* p : test::BuildPlugins().List(INCAL_PLUGIN_MODEL)) {
    const Model m(*p, {}, "test");
    EXPECT_TRUE(m.has_normal_form()) << p->plugin->name;
  }
}

TEST(NormalForm, ReproducesEachModelsEvaluationTo1e13) {
  std::mt19937_64 rng(2026);
  std::normal_distribution<double> z(0.0, 1.0);
  for (const FormCase& fc : AllFormCases()) {
    SCOPED_TRACE(Label(fc));
    SimulationConfig sc = test::StandConfig(fc.plugin, fc.options, 7);
    if (fc.temperature_order > 0) {
      sc.temperature.values_c = {5, 45, 85};
      sc.temperature.order = fc.temperature_order;
    }
    const Simulation sim = Simulate(sc, test::BuildPlugins());
    Model m(test::BuildPlugins().Find(INCAL_PLUGIN_MODEL, fc.plugin), fc.options, "test");
    m.SetConstants(sim.constants);
    // The simulator's random truth, each coefficient moved again at random
    // by a few percent of its size (temperature blocks by a few percent of
    // theirs), so no term is special.
    std::vector<double> p = sim.truth;
    for (double& v : p) v += 0.03 * z(rng) * (std::abs(v) > 0 ? std::abs(v) : 1e-3);
    const NormalFormTerms terms = StateNormalForm(m, p, TemperatureSpec{sc.temperature.order, sc.temperature.reference_c});
    ASSERT_EQ(terms.temperature_order(), fc.temperature_order);

    const size_t n = sim.data.size();
    std::unique_ptr<TemperatureTerms> tt;
    if (fc.temperature_order > 0)
      tt = std::make_unique<TemperatureTerms>(TemperatureSpec{sc.temperature.order, sc.temperature.reference_c}, sim.data.temp, m.num_parameters());
    std::vector<double> og(3 * n), ob(3 * n), scratch;
    EvaluateBatch(m, p.data(), tt.get(), nullptr, 0,
                  EvalRequest(n, sim.data.raw_g.data(), sim.data.raw_b.data(), og.data(), ob.data()), &scratch);
    double worst = 0;
    for (size_t s = 0; s < n; ++s) {
      const incal_normal_form nf = NormalFormAt(terms, tt ? sim.data.temp[s] : terms.reference_c);
      double g[3], b[3];
      ApplyNormalForm(nf, &sim.data.raw_g[3 * s], &sim.data.raw_b[3 * s], g, b);
      worst = std::max({worst, RelativeDifference(g, &og[3 * s]), RelativeDifference(b, &ob[3 * s])});
    }
    EXPECT_LE(worst, 1e-13);
    EXPECT_GT(n, 20u);
  }
}

// A plugin built for plugin interface 2.0 (its description ends before
// abi_minor) still loads and fits; it has no normal form, and the host
// never reads the entry 2.1 added (the test plugin's aborts if called).
TEST(NormalForm, PluginBuiltForInterface20LoadsWithoutOne) {
  static const PluginRegistry plugins(test::PluginDirs({INCAL_TEST_PLUGIN_DIR}));
  const Model m(plugins.Find(INCAL_PLUGIN_MODEL, "test-abi-2-0"), {}, "test");
  EXPECT_FALSE(m.has_normal_form());
  const std::vector<double> p = m.Nominal(1.0, 1.0);
  try {
    m.NormalForm(p.data());
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("model 'test-abi-2-0'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("plugin interface 2.0"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace incal
