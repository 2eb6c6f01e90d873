// Fits are reentrant for every solver and model: eight threads at once,
// each reading the dataset file, fitting and writing its outputs, give the
// serial results exactly. (MUMPS inside Ipopt is not thread-safe: the ipopt
// plugin declares itself serial and the host serialises its solves.)
#include <gtest/gtest.h>

#include <thread>

#include "incal/fit_outputs.h"
#include "incal/output_set.h"
#include "test_support.h"

namespace incal {
namespace {

TEST(Concurrency, IpoptDeclaresItselfSerial) {
  for (const LoadedPlugin* solver : test::BuildPlugins().List(INCAL_PLUGIN_SOLVER))
    EXPECT_EQ(solver->plugin->concurrency,
              std::string(solver->plugin->name) == "ipopt" ? INCAL_CONCURRENCY_SERIAL : INCAL_CONCURRENCY_REENTRANT)
        << solver->plugin->name;
}

TEST(Concurrency, EverySolverAndModelFitsFromEightThreadsAsSerially) {
  test::TempDir dir("concurrent");
  for (const LoadedPlugin* model : test::BuildPlugins().List(INCAL_PLUGIN_MODEL)) {
    const std::string model_name = model->plugin->name;
    SimulationConfig sc = test::StandConfig(model_name, {}, 21);
    sc.output_dir = dir / model_name;
    const Simulation sim = Simulate(sc, test::BuildPlugins());
    WriteSimulation(sc, sim);
    for (const LoadedPlugin* solver : test::BuildPlugins().List(INCAL_PLUGIN_SOLVER)) {
      FitConfig fc = test::FitConfigFor(sc, solver->plugin->name);
      fc.dataset.path = sc.output_dir + "/stand.csv";
      const FitResult serial = Fit(fc, test::BuildPlugins());
      ASSERT_EQ(serial.status, FitStatus::kConverged) << model_name << " " << solver->plugin->name;
      std::vector<FitResult> results(8);
      std::vector<std::string> errors(8);
      std::vector<std::thread> threads;
      for (size_t t = 0; t < results.size(); ++t)
        threads.emplace_back([&, t] {
          try {
            results[t] = Fit(fc, test::BuildPlugins());
            WriteFitOutputs(results[t], dir / (model_name + "-" + solver->plugin->name + "-" + std::to_string(t)));
          } catch (const std::exception& e) {
            errors[t] = e.what();
          }
        });
      for (auto& t : threads) t.join();
      for (size_t t = 0; t < results.size(); ++t) {
        ASSERT_EQ(errors[t], "") << model_name << " " << solver->plugin->name;
        EXPECT_EQ(results[t].final_params, serial.final_params) << model_name << " " << solver->plugin->name;
        std::string why;
        EXPECT_TRUE(VerifyOutputSet(dir / (model_name + "-" + solver->plugin->name + "-" + std::to_string(t)), &why))
            << why;
      }
    }
  }
}

}  // namespace
}  // namespace incal
