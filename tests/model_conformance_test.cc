// One conformance suite for every model plugin found in the build tree
// (STYLE.md): identity at nominal, Jacobian against central differences,
// recovery of simulated truth within 4 sigma, and sigmas consistent with the
// simulated noise over many seeds. A new model plugin joins by being built;
// option variants worth covering are listed in kVariants.
#include <cmath>
#include <map>
#include <random>

#include <gtest/gtest.h>

#include "fit/fit.h"
#include "jobs/simulate.h"
#include "plugin_host/model.h"
#include "test_support.h"

namespace incal {
namespace {

struct ModelCase {
  std::string plugin;
  OptionList options;
  std::string label;
  int temperature_order = 0;  // > 0: simulated at 5, 45, 85 C and fitted with temperature terms
};

struct Variant {
  OptionList options;
  int temperature_order = 0;
};

void PrintTo(const ModelCase& c, std::ostream* os) { *os << c.label; }

// Option variants beyond the defaults, per plugin name.
const std::multimap<std::string, Variant> kVariants = {
    {"linear21", Variant{{{"rotation", "exact"}}}},
    {"linear21", Variant{{{"jacobian", "jet"}}}},
    {"full-matrix", Variant{{{"jacobian", "jet"}}}},
    {"polynomial", Variant{{{"order", "1"}}}},
    {"polynomial", Variant{{{"order", "3"}, {"jacobian", "jet"}}}},
    {"polynomial", Variant{{{"order", "5"}, {"matrix", "full"}}}},      // 48 coefficients
    {"polynomial", Variant{{{"order", "4"}, {"rotation", "exact"}}}},   // 39 coefficients
    {"linear21", Variant{{}, 1}},                                       // 42 with temperature
    {"polynomial", Variant{{{"order", "3"}}, 1}},                       // 66 with temperature
};

std::vector<ModelCase> AllModelCases() {
  std::vector<ModelCase> cases;
  for (const LoadedPlugin* p : test::BuildPlugins().List(INCAL_PLUGIN_MODEL)) {
    const std::string name = p->plugin->name;
    cases.push_back({name, {}, name});
    auto range = kVariants.equal_range(name);
    for (auto it = range.first; it != range.second; ++it) {
      std::string label = name;
      for (const auto& o : it->second.options) label += "_" + o.first + "_" + o.second;
      if (it->second.temperature_order) label += "_temperature_" + std::to_string(it->second.temperature_order);
      cases.push_back({name, it->second.options, label, it->second.temperature_order});
    }
  }
  for (auto& c : cases)
    for (auto& ch : c.label)
      if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return cases;
}

class ModelConformance : public testing::TestWithParam<ModelCase> {
 protected:
  Model MakeModel() const {
    return Model(test::BuildPlugins().Find(INCAL_PLUGIN_MODEL, GetParam().plugin), GetParam().options, "test");
  }
  SimulationConfig Stand(unsigned long seed) const {
    SimulationConfig c = test::StandConfig(GetParam().plugin, GetParam().options, seed);
    if (GetParam().temperature_order > 0) {
      c.temperature.values_c = {5, 45, 85};
      c.temperature.order = GetParam().temperature_order;
    }
    return c;
  }
};

TEST_P(ModelConformance, NominalIsUniformScale) {
  Model m = MakeModel();
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-30000, 30000);
  const size_t n = 16;
  std::vector<double> rg(3 * n), rb(3 * n);
  for (auto& v : rg) v = u(rng);
  for (auto& v : rb) v = u(rng);
  m.Prepare(rg.data(), rb.data(), n);
  for (double scale : {1.0, 5e-5}) {
    const std::vector<double> p = m.Nominal(scale, 2.0 * scale);
    std::vector<double> og(3 * n), ob(3 * n);
    incal_model_eval q{n, p.data(), 0, rg.data(), rb.data(), og.data(), ob.data(), nullptr, nullptr, nullptr, nullptr, nullptr};
    m.Evaluate(q);
    for (size_t i = 0; i < 3 * n; ++i) {
      if (m.UsesTriad(INCAL_TRIAD_GRAVITY)) {
        ASSERT_NEAR(og[i], scale * rg[i], 1e-12 * std::fabs(scale * 30000));
      }
      if (m.UsesTriad(INCAL_TRIAD_MAGNETIC)) {
        ASSERT_NEAR(ob[i], 2 * scale * rb[i], 1e-12 * std::fabs(scale * 60000));
      }
    }
  }
}

TEST_P(ModelConformance, JacobianMatchesCentralDifferences) {
  SimulationConfig sc = Stand(11);
  sc.schedule.kind = ScheduleKind::kRandom;
  sc.schedule.count = 40;
  const Simulation sim = Simulate(sc, test::BuildPlugins());
  Model m = MakeModel();
  m.SetConstants(sim.constants);
  const size_t n = sim.data.size(), P = m.num_parameters();
  const std::vector<double> nominal = m.Nominal(1.0 / sc.raw_per_unit_g, 1.0 / sc.raw_per_unit_b);
  for (int triad : {INCAL_TRIAD_GRAVITY, INCAL_TRIAD_MAGNETIC}) {
    if (!m.UsesTriad(triad)) continue;
    const std::vector<size_t>& cols = m.columns(triad);
    const bool g = triad == INCAL_TRIAD_GRAVITY;
    auto eval = [&](const std::vector<double>& p, std::vector<double>* out, std::vector<double>* jac) {
      incal_model_eval q{};
      q.n = n;
      q.params = p.data();
      (g ? q.raw_g : q.raw_b) = g ? sim.data.raw_g.data() : sim.data.raw_b.data();
      out->assign(3 * n, 0.0);
      (g ? q.out_g : q.out_b) = out->data();
      if (jac) {
        jac->assign(3 * n * cols.size(), 0.0);
        (g ? q.jac_g : q.jac_b) = jac->data();
      }
      m.Evaluate(q);
    };
    std::vector<double> out, jac;
    eval(sim.truth, &out, &jac);
    for (size_t c = 0; c < cols.size(); ++c) {
      const size_t k = cols[c];
      // Step relative to the coefficient's natural size.
      const double size = m.kind(k) == INCAL_KIND_SCALE || m.kind(k) == INCAL_KIND_MATRIX
                              ? std::fabs(nominal[k]) + std::fabs(sim.truth[k])
                          : m.kind(k) == INCAL_KIND_BIAS ? (g ? sc.reference.gravity : sc.reference.field_nT)
                                                         : 1.0;
      const double h = 1e-6 * (size > 0 ? size : 1.0);
      std::vector<double> pp = sim.truth, pm = sim.truth, op, om;
      pp[k] += h;
      pm[k] -= h;
      eval(pp, &op, nullptr);
      eval(pm, &om, nullptr);
      double num2 = 0, diff2 = 0;
      for (size_t i = 0; i < 3 * n; ++i) {
        const double fd = (op[i] - om[i]) / (2 * h);
        const double an = jac[i * cols.size() + c];
        num2 += an * an;
        diff2 += (fd - an) * (fd - an);
      }
      // Central differences: truncation O(h^2) plus rounding ~eps |out| / h.
      const double out_scale = g ? sc.reference.gravity : sc.reference.field_nT;
      const double tol = 1e-6 * std::sqrt(num2) + 1e-9 * out_scale / h * std::sqrt(3.0 * n);
      EXPECT_LE(std::sqrt(diff2), tol) << "column " << m.parameter_names()[k];
    }
    for (size_t k = 0; k < P; ++k)
      if (std::find(cols.begin(), cols.end(), k) == cols.end()) {
        std::vector<double> pp = sim.truth, op;
        pp[k] += 1e-3 * (std::fabs(pp[k]) + 1.0);
        eval(pp, &op, nullptr);
        EXPECT_EQ(op, out) << m.parameter_names()[k] << " is not in the triad's column list but changes it";
      }
  }
}

// Fits one simulated stand of the case's model.
FitResult FitSimulated(const SimulationConfig& sc, Simulation* sim_out) {
  *sim_out = Simulate(sc, test::BuildPlugins());
  auto data = std::make_shared<Dataset>(sim_out->data);
  FitConfig fc = test::FitConfigFor(sc);
  fc.temperature = {sc.temperature.order, sc.temperature.reference_c};
  return Fit(fc, test::BuildPlugins(), data);
}

TEST_P(ModelConformance, RecoversSimulatedTruthWithinFourSigma) {
  for (unsigned long seed = 1; seed <= 6; ++seed) {
    Simulation sim;
    const FitResult r = FitSimulated(Stand(seed), &sim);
    ASSERT_EQ(r.status, FitStatus::kConverged) << r.status_message;
    ASSERT_TRUE(r.assessment.uncertainty.valid);
    for (size_t i = 0; i < r.coefficients.size(); ++i) {
      const auto& c = r.coefficients[i];
      ASSERT_TRUE(c.sigma.has_value());
      EXPECT_LT(std::fabs(c.value - sim.truth[i]), 4.0 * *c.sigma)
          << "seed " << seed << " " << c.name << ": fitted " << c.value << " truth " << sim.truth[i] << " sigma "
          << *c.sigma;
    }
  }
}

TEST_P(ModelConformance, SigmasConsistentWithSimulatedNoise) {
  const int kSeeds = 40;
  std::vector<std::vector<double>> z;  // per coefficient, per seed
  double pooled = 0;
  size_t count = 0;
  for (int seed = 100; seed < 100 + kSeeds; ++seed) {
    Simulation sim;
    const SimulationConfig sc = Stand(seed);
    const FitResult r = FitSimulated(sc, &sim);
    ASSERT_EQ(r.status, FitStatus::kConverged) << r.status_message;
    z.resize(r.coefficients.size());
    for (size_t i = 0; i < r.coefficients.size(); ++i) {
      const double zi = (r.coefficients[i].value - sim.truth[i]) / *r.coefficients[i].sigma;
      z[i].push_back(zi);
      pooled += zi * zi;
      ++count;
    }
    // Noise estimate per group: relative sd of a sigma estimated from m
    // residuals is 1/sqrt(2m); allow 4 of them.
    for (size_t k = 0; k < r.prepared.residual_groups.size(); ++k) {
      const double est = r.assessment.uncertainty.group_sigma[k] * r.prepared.residual_groups[k].sigma;
      const double truth = r.prepared.residual_groups[k].name == "gravity" ? sc.noise_g : sc.noise_b;
      const double rel = 4.0 / std::sqrt(2.0 * r.assessment.uncertainty.group_dof[k]);
      EXPECT_NEAR(est / truth, 1.0, rel) << r.prepared.residual_groups[k].name << " seed " << seed;
    }
  }
  // The sample sd of kSeeds standard normals has relative sd 1/sqrt(2(kSeeds-1)); 4 of them.
  const double band = 4.0 / std::sqrt(2.0 * (kSeeds - 1));
  for (size_t i = 0; i < z.size(); ++i) {
    double m = 0, s = 0;
    for (double v : z[i]) m += v / kSeeds;
    for (double v : z[i]) s += (v - m) * (v - m) / (kSeeds - 1);
    EXPECT_NEAR(std::sqrt(s), 1.0, band) << "coefficient " << i << ": reported sigmas do not match the scatter";
  }
  // Pooled: count values, correlated within a seed, so allow 5 sd of sqrt(1/(2 count)).
  EXPECT_NEAR(std::sqrt(pooled / count), 1.0, 5.0 / std::sqrt(2.0 * count));
}

INSTANTIATE_TEST_SUITE_P(AllModels, ModelConformance, testing::ValuesIn(AllModelCases()),
                         [](const testing::TestParamInfo<ModelCase>& info) { return info.param.label; });

}  // namespace
}  // namespace incal
