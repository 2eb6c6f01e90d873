// objective.estimate: the reference's totals and dip fitted as coefficients,
// by both objectives.
#include <cmath>

#include <gtest/gtest.h>

#include "base/errors.h"
#include "fit/fit.h"
#include "fit/fit_stages.h"
#include "outputs/fit_outputs.h"
#include "test_support.h"

namespace incal {
namespace {

const PluginRegistry& Plugins() {
  static const PluginRegistry r(test::PluginDirs({INCAL_TEST_PLUGIN_DIR}));
  return r;
}

// objective.estimate: the reference's own coefficients, with exact
// derivatives, for both objectives.
TEST(ReferenceEstimate, JacobianMatchesCentralDifferencesForBothObjectives) {
  SimulationConfig sc = test::StandConfig("linear21", {}, 13);
  const Simulation sim = Simulate(sc, Plugins());
  for (const ObjectiveKind kind : {ObjectiveKind::kReference, ObjectiveKind::kInvariant}) {
    FitConfig fc = test::FitConfigFor(sc);
    fc.objective.kind = kind;
    fc.objective.estimate = {true, true, true};
    fc.fixed = {"K_Gx", "K_Gy", "K_Gz", "K_Bx", "K_By", "K_Bz"};  // so that the totals are separable
    FitResult r;
    FitSetup setup = PrepareFit(fc, Plugins(), std::make_shared<Dataset>(sim.data), &r);
    ASSERT_EQ(setup.objective->reference_parameters().size(), 3u);
    EXPECT_EQ(setup.table.names.back(), "dip_ref");
    auto problem = setup.Problem(*setup.objective, setup.map);
    std::vector<double> p = setup.start.empty() ? r.prepared.initial : setup.start;
    p[p.size() - 3] *= 1.01, p[p.size() - 2] *= 0.99, p[p.size() - 1] += 0.7;  // away from the configured values
    SCOPED_TRACE(ToString(kind));
    test::ExpectJacobianMatchesCentralDifferences(*problem, setup.map.ToFree(p), 1e-6);
  }
}

// A stand whose dip is not known well: configured 0.5 deg off, estimated.
TEST(ReferenceEstimate, DipIsRecoveredWithItsSigmaByBothObjectives) {
  SimulationConfig sc = test::StandConfig("linear21", {}, 37);
  const Simulation sim = Simulate(sc, Plugins());
  for (const ObjectiveKind kind : {ObjectiveKind::kReference, ObjectiveKind::kInvariant}) {
    SCOPED_TRACE(ToString(kind));
    FitConfig fc = test::FitConfigFor(sc);
    fc.objective.kind = kind;
    fc.reference.dip_deg = sc.reference.dip_deg - 0.5;
    fc.objective.estimate.dip = true;
    const FitResult r = Fit(fc, Plugins(), std::make_shared<Dataset>(sim.data));
    ASSERT_EQ(r.status, FitStatus::kConverged) << r.status_message;
    const CoefficientReport& dip = r.coefficients.back();
    ASSERT_EQ(dip.name, "dip_ref");
    EXPECT_EQ(dip.unit, "deg");
    ASSERT_TRUE(dip.sigma.has_value());
    EXPECT_LT(std::fabs(dip.value - sc.reference.dip_deg), 4 * *dip.sigma) << dip.value << " +- " << *dip.sigma;
    EXPECT_LT(*dip.sigma, 0.05);
    EXPECT_DOUBLE_EQ(r.evaluation.reference.dip_deg, dip.value);  // the results are judged against the estimate
    for (size_t i = 0; i + 1 < r.coefficients.size(); ++i)
      EXPECT_LT(std::fabs(r.coefficients[i].value - sim.truth[i]), 4 * *r.coefficients[i].sigma) << r.coefficients[i].name;
    // coefficients.yaml carries the estimated reference, not as a model parameter.
    const std::string yaml = ToCoefficientsFile(r).ToYaml();
    EXPECT_EQ(yaml.find("dip_ref"), std::string::npos);
    EXPECT_NE(ReportJson(r).find("\"estimated\": [\n      \"dip\""), std::string::npos) << ReportJson(r).substr(0, 900);
  }
}

TEST(ReferenceEstimate, ATotalWithItsScaleFreeIsRefusedWithTheReason) {
  SimulationConfig sc = test::StandConfig("linear21", {}, 3);
  const Simulation sim = Simulate(sc, Plugins());
  FitConfig fc = test::FitConfigFor(sc);
  fc.objective.estimate.field = true;
  try {
    Fit(fc, Plugins(), std::make_shared<Dataset>(sim.data));
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("objective.estimate: field"), std::string::npos) << m;
    EXPECT_NE(m.find("K_Bx, K_By, K_Bz are free"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace incal
