// Fits are reentrant for every solver and model: eight threads at once,
// each reading the dataset file, fitting and writing its outputs, give the
// serial results exactly. (MUMPS inside Ipopt is not thread-safe: the ipopt
// plugin declares itself serial and the host serialises its solves.)
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "base/errors.h"
#include "base/ordered_blocks.h"
#include "base/parallel_for.h"
#include "data/dataset.h"
#include "io/input_file.h"
#include "io/output_set.h"
#include "outputs/fit_outputs.h"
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
        EXPECT_EQ(results[t].assessment.final_params, serial.assessment.final_params)
            << model_name << " " << solver->plugin->name;
        std::string why;
        EXPECT_TRUE(VerifyOutputSet(dir / (model_name + "-" + solver->plugin->name + "-" + std::to_string(t)), &why))
            << why;
      }
    }
  }
}

// Work spread over threads arrives in order, and the first error stops it.
TEST(Concurrency, OrderedPipelineDeliversInReadOrderAndRethrows) {
  using Item = std::pair<int, int>;  // (index, work done on it)
  for (int threads : {1, 2, 5}) {
    int next = 0;
    std::vector<int> seen;
    OrderedPipeline<Item>(
        threads, 2,
        [&](Item* b) {
          if (next == 1000) return false;
          b->first = next++;
          return true;
        },
        [](Item* b) { b->second = b->first * b->first; },
        [&](Item* b) {
          EXPECT_EQ(b->second, b->first * b->first);
          seen.push_back(b->first);
        });
    ASSERT_EQ(seen.size(), 1000u) << threads;
    for (int i = 0; i < 1000; ++i) ASSERT_EQ(seen[i], i) << threads;
    next = 0;
    auto bad_read = [&](Item* b) {
      if (next == 600) throw std::runtime_error("line 600: bad");
      b->first = next++;
      return true;
    };
    EXPECT_THROW(OrderedPipeline<Item>(
                     threads, 2, bad_read, [](Item*) {}, [](Item*) {}),
                 std::runtime_error);
    next = 0;
    int consumed = 0;
    EXPECT_THROW(OrderedPipeline<Item>(
                     threads, 2,
                     [&](Item* b) {
                       b->first = next++;
                       return next <= 1000;
                     },
                     [](Item*) {},
                     [&](Item*) {
                       if (++consumed == 10) throw std::runtime_error("disk full");
                     }),
                 std::runtime_error);
    EXPECT_EQ(consumed, 10);
  }
}

// A dataset parsed on several threads is the dataset of one thread, and the
// error reported is the first in the file whichever thread meets it.
TEST(Concurrency, DatasetParsedOnThreadsEqualsOneThread) {
  std::string csv = "# serial: T1\nstation,gx,gy,gz,bx,by,bz,inc,tf,azi,note\n";
  for (int i = 0; i < 20000; ++i) {
    if (i % 997 == 0) csv += "# a comment\n\n";
    const std::string id = i % 5 == 0 ? "\"S," + std::to_string(i) + "\"" : "S" + std::to_string(i);
    csv += id + "," + std::to_string(0.001 * i) + ",0.5,-0.25,12000.5,-3e3,45000," + std::to_string(i % 180) +
           ",90,180.5,n" + std::to_string(i) + "\n";
  }
  DatasetSpec spec;
  spec.path = "mem.csv";
  spec.text_columns = {"note"};
  DatasetRequirements need;
  need.gravity = need.magnetic = need.angles = true;
  auto parse = [&](const std::string& text, int threads) {
    TextLines lines(text);
    return ParseDataset(lines, spec, need, threads);
  };
  const Dataset one = parse(csv, 1);
  ASSERT_EQ(one.size(), 20000u);
  for (int threads : {2, 3, 8}) {
    const Dataset many = parse(csv, threads);
    EXPECT_EQ(many.station, one.station) << threads;
    EXPECT_EQ(many.line, one.line) << threads;
    EXPECT_EQ(many.raw_g, one.raw_g) << threads;
    EXPECT_EQ(many.raw_b, one.raw_b) << threads;
    ASSERT_EQ(many.angles.size(), one.angles.size());
    for (size_t s = 0; s < one.angles.size(); s += 1000) EXPECT_EQ(many.angles[s].azi_deg, one.angles[s].azi_deg);
    EXPECT_EQ(many.text.at("note"), one.text.at("note")) << threads;
    EXPECT_EQ(many.metadata, one.metadata) << threads;
  }
  // Two bad rows far apart (different blocks, different workers): the first
  // one is reported, as with one thread.
  std::string bad = csv;
  auto break_row = [&](int row, const char* with) {
    size_t pos = bad.find("\nS" + std::to_string(row) + ",");
    ASSERT_NE(pos, std::string::npos);
    pos = bad.find(',', pos + 1);
    bad.insert(pos + 1, with);
  };
  break_row(15001, "x");
  break_row(4001, "y");
  std::string expected;
  try {
    parse(bad, 1);
  } catch (const DataError& e) {
    expected = e.what();
  }
  ASSERT_NE(expected.find("not a number"), std::string::npos) << expected;
  for (int threads : {2, 3, 8}) {
    try {
      parse(bad, threads);
      ADD_FAILURE() << "no error on " << threads << " threads";
    } catch (const DataError& e) {
      EXPECT_EQ(std::string(e.what()), expected) << threads;
    }
  }
}

// stations.csv formatted on several threads is the text of one thread.
TEST(Concurrency, StationsCsvIsTheSameOnAnyNumberOfThreads) {
  SimulationConfig sc = test::StandConfig("linear21", {}, 5);
  sc.schedule.kind = ScheduleKind::kRandom;
  sc.schedule.count = 3000;
  test::TempDir dir("stations-threads");
  sc.output_dir = dir / "data";
  WriteSimulation(sc, Simulate(sc, test::BuildPlugins()));
  FitConfig fc = test::FitConfigFor(sc, "gauss-newton");
  fc.dataset.path = sc.output_dir + "/stand.csv";
  const FitResult one = Fit(fc, test::BuildPlugins());
  fc.threads = 3;
  const FitResult three = Fit(fc, test::BuildPlugins());
  EXPECT_EQ(one.assessment.final_params, three.assessment.final_params);
  const std::string expected = StationsCsv(*one.data, one.evaluation.after, &one);
  for (int threads : {1, 2, 3, 8})
    for (size_t block : {1, 100, 2999, 3000, 5000}) {
      std::string text;
      WriteStationsCsv(
          *three.data, three.evaluation.after, &three, [&](const std::string& t) { text += t; }, block, threads);
      EXPECT_EQ(text, expected) << threads << " threads, blocks of " << block;
    }
}

// Every index once, from one caller or several at a time, nested or not
// (the worker pool serves one section; the others use threads of their own),
// and the first error is rethrown after the rest have stopped.
TEST(Concurrency, ParallelForRunsEachIndexOnceAndRethrows) {
  for (int threads : {1, 2, 3, 8}) {
    std::vector<std::atomic<int>> hits(1000);
    ParallelFor(threads, hits.size(), [&](size_t i, int worker) {
      EXPECT_GE(worker, 0);
      EXPECT_LT(worker, threads);
      ++hits[i];
    });
    for (size_t i = 0; i < hits.size(); ++i) ASSERT_EQ(hits[i], 1) << threads << " threads, index " << i;

    std::vector<std::atomic<int>> nested(40 * 50);
    ParallelFor(threads, 40, [&](size_t i, int) {
      ParallelFor(threads, 50, [&](size_t j, int) { ++nested[i * 50 + j]; });
    });
    for (size_t i = 0; i < nested.size(); ++i) ASSERT_EQ(nested[i], 1) << threads << " threads, nested " << i;

    std::vector<std::atomic<int>> shared(4 * 500);
    std::vector<std::thread> callers;
    for (int c = 0; c < 4; ++c)
      callers.emplace_back([&, c] { ParallelFor(threads, 500, [&](size_t i, int) { ++shared[c * 500 + i]; }); });
    for (auto& t : callers) t.join();
    for (size_t i = 0; i < shared.size(); ++i) ASSERT_EQ(shared[i], 1) << threads << " threads, caller index " << i;

    std::atomic<int> after_error{0};
    try {
      ParallelFor(threads, 100000, [&](size_t i, int) {
        if (i == 10) throw std::runtime_error("index 10");
        if (i > 50000) ++after_error;
      });
      ADD_FAILURE() << "no exception";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "index 10");
    }
    EXPECT_LT(after_error, 50000) << "the indices after an error are not all run";
  }
}

// Each of `threads` indices runs on its own thread at the same time: the
// pool's helpers join every section, its first one included.
TEST(Concurrency, ParallelForRunsOnAsManyThreadsAsAsked) {
  for (int threads : {2, 3, 2, 4}) {
    std::mutex mutex;
    std::condition_variable all_in;
    int arrived = 0;
    std::vector<int> saw(threads, 0);
    ParallelFor(threads, static_cast<size_t>(threads), [&](size_t i, int) {
      std::unique_lock<std::mutex> lock(mutex);
      ++arrived;
      all_in.notify_all();
      // No clock: an index left to run alone would wait here for ever, and
      // ctest's timeout (tests/CMakeLists.txt) reports the hang.
      all_in.wait(lock, [&] { return arrived == threads; });
      saw[i] = arrived;
    });
    for (int i = 0; i < threads; ++i) EXPECT_EQ(saw[i], threads) << threads << " threads: index " << i << " ran alone";
  }
}

// The normal equations, the per-station evaluation and every sum over the
// stations are taken over fixed chunks: a fit of more stations than one
// chunk holds is the same to the bit on any number of threads.
TEST(Concurrency, FitIsTheSameOnAnyNumberOfThreads) {
  SimulationConfig sc = test::StandConfig("linear21", {}, 9);
  sc.schedule.kind = ScheduleKind::kRandom;
  sc.schedule.count = 30000;  // several chunks of every stage
  test::TempDir dir("fit-threads");
  sc.output_dir = dir / "data";
  WriteSimulation(sc, Simulate(sc, test::BuildPlugins()));
  FitConfig fc = test::FitConfigFor(sc, "gauss-newton");
  fc.dataset.path = sc.output_dir + "/stand.csv";
  fc.holdout.kind = HoldoutSpec::kEvery;
  fc.holdout.every = 4;
  const FitResult one = Fit(fc, test::BuildPlugins());
  ASSERT_EQ(one.status, FitStatus::kConverged) << one.status_message;
  const std::string csv = StationsCsv(*one.data, one.evaluation.after, &one);
  auto same_stats = [](const SummaryStats& a, const SummaryStats& b) {
    return a.n == b.n && a.excluded == b.excluded && a.mean == b.mean && a.std == b.std && a.rms == b.rms &&
           a.max_abs == b.max_abs;
  };
  for (int threads : {2, 3, 8}) {
    fc.threads = threads;
    const FitResult r = Fit(fc, test::BuildPlugins());
    EXPECT_EQ(r.assessment.final_params, one.assessment.final_params) << threads;
    EXPECT_EQ(r.solve.iterations, one.solve.iterations) << threads;
    EXPECT_EQ(r.solve.cost_final, one.solve.cost_final) << threads;
    ASSERT_TRUE(r.assessment.uncertainty.valid);
    EXPECT_TRUE(r.assessment.uncertainty.sigma == one.assessment.uncertainty.sigma) << threads;
    EXPECT_EQ(r.evaluation.residual_rms_gravity, one.evaluation.residual_rms_gravity) << threads;
    EXPECT_EQ(r.evaluation.residual_rms_magnetic, one.evaluation.residual_rms_magnetic) << threads;
    EXPECT_EQ(r.evaluation.normalised_g, one.evaluation.normalised_g) << threads;
    EXPECT_EQ(r.evaluation.normalised_b, one.evaluation.normalised_b) << threads;
    for (auto pick : {&FitEvaluation::before_fit, &FitEvaluation::before_holdout, &FitEvaluation::after_fit,
                      &FitEvaluation::after_holdout}) {
      EXPECT_TRUE(same_stats((r.evaluation.*pick).inc, (one.evaluation.*pick).inc)) << threads;
      EXPECT_TRUE(same_stats((r.evaluation.*pick).tf, (one.evaluation.*pick).tf)) << threads;
      EXPECT_TRUE(same_stats((r.evaluation.*pick).azi, (one.evaluation.*pick).azi)) << threads;
    }
    EXPECT_TRUE(same_stats(r.evaluation.qc_after.field_total, one.evaluation.qc_after.field_total)) << threads;
    EXPECT_TRUE(same_stats(r.evaluation.qc_before.dip, one.evaluation.qc_before.dip)) << threads;
    EXPECT_EQ(StationsCsv(*r.data, r.evaluation.after, &r), csv) << threads;
  }
}

}  // namespace
}  // namespace incal
