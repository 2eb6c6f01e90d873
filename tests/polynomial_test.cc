// polynomial: order 1 reproduces linear21 / full-matrix to rounding (with K
// and M scaled by the normalisation c), names and counts as docs/models.md.
#include <algorithm>
#include <cmath>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>

#include "fit/fit.h"
#include "plugin_host/model.h"
#include "test_support.h"

namespace incal {
namespace {

FitResult FitModel(const Simulation& sim, const SimulationConfig& sc, const std::string& model, const OptionList& o) {
  FitConfig fc = test::FitConfigFor(sc);
  fc.model = {model, o};
  return Fit(fc, test::BuildPlugins(), std::make_shared<Dataset>(sim.data));
}

void ExpectSameFit(const FitResult& base, const FitResult& poly, const std::vector<size_t>& scaled_g,
                   const std::vector<size_t>& scaled_b) {
  ASSERT_EQ(base.status, FitStatus::kConverged);
  ASSERT_EQ(poly.status, FitStatus::kConverged);
  ASSERT_EQ(poly.coefficients.size(), base.coefficients.size());
  const double cg = poly.prepared.constants[0], cb = poly.prepared.constants[1];
  for (size_t i = 0; i < base.coefficients.size(); ++i) {
    EXPECT_EQ(poly.coefficients[i].name, base.coefficients[i].name);
    double expected = base.coefficients[i].value, sigma = *base.coefficients[i].sigma;
    if (std::count(scaled_g.begin(), scaled_g.end(), i)) expected *= cg, sigma *= cg;
    if (std::count(scaled_b.begin(), scaled_b.end(), i)) expected *= cb, sigma *= cb;
    EXPECT_NEAR(poly.coefficients[i].value, expected, 1e-6 * sigma) << base.coefficients[i].name;
    EXPECT_NEAR(*poly.coefficients[i].sigma / sigma, 1.0, 1e-6) << base.coefficients[i].name;
  }
  for (size_t s = 0; s < base.evaluation.after.g.size(); ++s) {
    ASSERT_LT((poly.evaluation.after.g[s] - base.evaluation.after.g[s]).norm(), 1e-12);
    ASSERT_LT((poly.evaluation.after.b[s] - base.evaluation.after.b[s]).norm(), 1e-7);
  }
}

TEST(Polynomial, OrderOneTriangularIsLinear21) {
  const SimulationConfig sc = test::StandConfig("linear21", {}, 12);
  const Simulation sim = Simulate(sc, test::BuildPlugins());
  ExpectSameFit(FitModel(sim, sc, "linear21", {}), FitModel(sim, sc, "polynomial", {{"order", "1"}}), {0, 1, 2},
                {6, 7, 8});
}

TEST(Polynomial, OrderOneFullIsFullMatrix) {
  const SimulationConfig sc = test::StandConfig("full-matrix", {}, 13);
  const Simulation sim = Simulate(sc, test::BuildPlugins());
  ExpectSameFit(FitModel(sim, sc, "full-matrix", {}),
                FitModel(sim, sc, "polynomial", {{"order", "1"}, {"matrix", "full"}}), {0, 1, 2, 3, 4, 5, 6, 7, 8},
                {12, 13, 14, 15, 16, 17, 18, 19, 20});
}

TEST(Polynomial, AnalyticJacobianMatchesJets) {
  for (const OptionList& options :
       {OptionList{{"order", "1"}}, OptionList{{"order", "3"}}, OptionList{{"order", "5"}, {"matrix", "full"}},
        OptionList{{"order", "2"}, {"matrix", "full"}}}) {
    const SimulationConfig sc = test::StandConfig("polynomial", options, 15);
    const Simulation sim = Simulate(sc, test::BuildPlugins());
    OptionList jet_options = options;
    jet_options.push_back({"jacobian", "jet"});
    Model analytic(test::BuildPlugins().Find(INCAL_PLUGIN_MODEL, "polynomial"), options, "t");
    Model jet(test::BuildPlugins().Find(INCAL_PLUGIN_MODEL, "polynomial"), jet_options, "t");
    analytic.SetConstants(sim.constants);
    jet.SetConstants(sim.constants);
    test::ExpectSameEvaluation(analytic, jet, sim.truth, sim.data, 1e-14, 1e-9);
  }
}

TEST(Polynomial, CountsAndNamesAsSpecified) {
  for (int order = 1; order <= 5; ++order)
    for (const char* matrix : {"triangular", "full"}) {
      Model m(test::BuildPlugins().Find(INCAL_PLUGIN_MODEL, "polynomial"),
              {{"order", std::to_string(order)}, {"matrix", matrix}}, "t");
      const size_t base = std::string(matrix) == "full" ? 24 : 21;
      EXPECT_EQ(m.num_parameters(), base + 6 * (order - 1)) << order << matrix;
      if (order >= 2) {
        EXPECT_EQ(m.parameter_names()[base], "C2_Gx");
        EXPECT_EQ(m.parameter_names()[base + 5], "C2_Bz");
      }
      if (order == 5) {
        EXPECT_EQ(m.parameter_names().back(), "C5_Bz");
      }
    }
}

TEST(Polynomial, ApplyReusesTheStoredNormalisation) {
  const SimulationConfig sc = test::StandConfig("polynomial", {{"order", "3"}}, 14);
  const Simulation sim = Simulate(sc, test::BuildPlugins());
  test::TempDir dir("poly-apply");
  test::WriteFile(dir / "stand.csv", SimulationCsv(sim.data));
  test::WriteFile(dir / "fit.yaml",
                  "dataset: {path: stand.csv}\nreference: {gravity: 1.0, field_nT: 50000.0, dip_deg: 60.0}\n"
                  "model: {plugin: polynomial, options: {order: 3}}\noutput: {dir: out}\n");
  ASSERT_EQ(test::RunIncal("fit fit.yaml --quiet", dir.path().string()).exit_code, 0);
  // Apply to the first 10 rows only: a different median norm, so this only
  // matches if apply uses the stored constants rather than recomputing them.
  std::stringstream in(test::ReadFile(dir / "stand.csv"));
  std::string line, head;
  for (int i = 0; i < 11 && std::getline(in, line); ++i) head += line + "\n";
  test::WriteFile(dir / "head.csv", head);
  ASSERT_EQ(test::RunIncal("apply --coefficients out/coefficients.yaml --data head.csv --out head-applied.csv",
                           dir.path().string()).exit_code, 0);
  std::stringstream fit_rows(test::FitCsvAsApplyCsv(test::ReadFile(dir / "out/stations.csv"))),
      app_rows(test::ReadFile(dir / "head-applied.csv"));
  std::string f, a;
  std::getline(fit_rows, f);
  std::getline(app_rows, a);
  for (int i = 0; i < 10; ++i) {
    std::getline(fit_rows, f);
    std::getline(app_rows, a);
    EXPECT_EQ(f, a);
  }
}

}  // namespace
}  // namespace incal
