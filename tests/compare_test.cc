// incal compare: folds, the same numbers as plain fits, failed variants,
// coverage warnings, --jobs, the founding paper's comparison, config errors.
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "base/errors.h"
#include "jobs/compare.h"
#include "jobs/compare_outputs.h"
#include "jobs/simulate.h"
#include "outputs/fit_outputs.h"
#include "test_support.h"

namespace incal {
namespace {

using test::ReadFile;
using test::RunIncal;
using test::StandDataset;
using test::TempDir;
using test::WriteStand;
using test::WriteFile;

std::vector<std::map<std::string, std::string>> ReadCsv(const std::string& text) {
  // The comparison files' text fields here hold no commas or quotes except in
  // `warnings` and `message`, which these tests do not read: split on commas
  // outside quotes.
  std::vector<std::map<std::string, std::string>> rows;
  std::istringstream in(text);
  std::string line;
  std::vector<std::string> header;
  while (std::getline(in, line)) {
    std::vector<std::string> f(1);
    bool quoted = false;
    for (char c : line) {
      if (c == '"') quoted = !quoted;
      else if (c == ',' && !quoted) f.emplace_back();
      else f.back() += c;
    }
    if (header.empty()) {
      header = f;
      continue;
    }
    std::map<std::string, std::string> row;
    for (size_t i = 0; i < header.size() && i < f.size(); ++i) row[header[i]] = f[i];
    rows.push_back(row);
  }
  return rows;
}

TEST(Compare, KFoldNumbersEqualALoopOfPlainFits) {
  TempDir dir("kfold-equal");
  WriteStand(dir);
  WriteFile(dir / "compare.yaml", R"(base: fit.yaml
variants:
  - {name: linear21}
  - {name: full-matrix, set: {model: full-matrix}}
validation: {kind: kfold, k: 4, seed: 3}
)");
  const CompareConfig config = LoadCompareConfig(dir / "compare.yaml");
  const Comparison c = RunComparison(config, test::BuildPlugins(), {1, nullptr});
  ASSERT_EQ(c.outcomes.size(), 2u);
  const Dataset& d = *c.datasets[0];
  for (const VariantOutcome& o : c.outcomes) {
    ASSERT_EQ(o.folds.size(), 4u);
    std::vector<StationErrors> pooled(d.size());
    for (size_t f = 0; f < 4; ++f) {
      std::string ids;
      for (size_t s = 0; s < d.size(); ++s)
        if (c.folds[0][f].validation[s]) ids += (ids.empty() ? "" : ", ") + d.station[s];
      std::vector<std::string> set = {"evaluation.holdout={stations: [" + ids + "]}"};
      if (o.variant == 1) set.push_back("model.plugin=full-matrix");
      const FitResult plain = Fit(LoadFitConfig(dir / "fit.yaml", set), test::BuildPlugins());
      const ComparisonRow& row = o.folds[f];
      EXPECT_EQ(row.status, StatusOf(plain.status));
      EXPECT_EQ(*row.cost, plain.solve.cost_final);
      EXPECT_EQ(*row.iterations, plain.solve.iterations);
      EXPECT_EQ(row.n_val, plain.prepared.holdout_stations);
      EXPECT_EQ(row.val.inc.rms, plain.evaluation.after_holdout.inc.rms);
      EXPECT_EQ(row.val.tf.rms, plain.evaluation.after_holdout.tf.rms);
      EXPECT_EQ(row.val.azi.rms, plain.evaluation.after_holdout.azi.rms);
      EXPECT_EQ(row.val.azi.max_abs, plain.evaluation.after_holdout.azi.max_abs);
      EXPECT_EQ(row.fit.azi.rms, plain.evaluation.after_fit.azi.rms);
      for (size_t s = 0; s < d.size(); ++s)
        if (plain.prepared.is_holdout[s]) pooled[s] = plain.evaluation.after.errors[s];
    }
    // The summary pools each station's error from the fold that held it out.
    const AngleErrorStats all = SummariseErrors(pooled, true);
    EXPECT_EQ(o.summary.val.inc.rms, all.inc.rms);
    EXPECT_EQ(o.summary.val.azi.rms, all.azi.rms);
    EXPECT_EQ(o.summary.n_val, d.size());
    // ... and its coefficients are those of the fit of every station.
    std::vector<std::string> set = {"evaluation.holdout=none"};
    if (o.variant == 1) set.push_back("model.plugin=full-matrix");
    const FitResult whole = Fit(LoadFitConfig(dir / "fit.yaml", set), test::BuildPlugins());
    ASSERT_TRUE(o.representative);
    ASSERT_EQ(o.representative->coefficients.size(), whole.coefficients.size());
    for (size_t k = 0; k < whole.coefficients.size(); ++k)
      EXPECT_EQ(o.representative->coefficients[k].value, whole.coefficients[k].value);
    EXPECT_EQ(*o.summary.bic, *o.summary.bic);  // defined
  }
}

// The same through the command line: comparison.csv and report.json print
// the same digits.
TEST(Compare, CommandLineFoldRowMatchesIncalFit) {
  TempDir dir("cli-equal");
  WriteStand(dir);
  WriteFile(dir / "compare.yaml", "base: fit.yaml\nvariants: [{name: linear21}]\nvalidation: {kind: kfold, k: 3}\n");
  ASSERT_EQ(RunIncal("compare compare.yaml --out cmp --quiet", dir.path().string()).exit_code, 0);
  const auto rows = ReadCsv(ReadFile(dir / "cmp/comparison.csv"));
  ASSERT_EQ(rows.size(), 4u);  // three folds and the summary
  EXPECT_EQ(rows[3].at("fold"), "all");
  const std::string json = ReadFile(dir / "cmp/comparison.json");
  // Fold 1's validation stations, as comparison.json lists them.
  const size_t start = json.find("\"validation_stations\": [") + 24;
  const std::string ids = json.substr(start, json.find(']', start) - start);
  ASSERT_FALSE(ids.empty());
  const auto fit = RunIncal("fit fit.yaml --out fold1 --quiet --set 'evaluation.holdout={stations: [" + ids + "]}'",
                            dir.path().string());
  ASSERT_EQ(fit.exit_code, 0) << fit.output;
  const std::string report = ReadFile(dir / "fold1/report.json");
  const size_t after = report.find("\"after\"");
  const size_t holdout = report.find("\"holdout\"", after);
  const size_t azi = report.find("\"azi\"", holdout);
  const size_t rms = report.find("\"rms\": ", azi) + 7;
  EXPECT_EQ(report.substr(rms, report.find_first_of(",}\n", rms) - rms), rows[0].at("val_rms_azi"));
}

TEST(Compare, ABrokenVariantIsAFailedRowNotAnAbort) {
  TempDir dir("broken");
  WriteStand(dir);
  WriteFile(dir / "compare.yaml", R"(base: fit.yaml
variants:
  - {name: good}
  - {name: no-such-model, set: {model.plugin: no-such-model}}
  - {name: one-iteration, set: {solver.options: {max_iterations: 1}}}
  - {name: bad-option, set: {model.options: {rotation: sideways}}}
validation: {kind: kfold, k: 3}
)");
  const auto r = RunIncal("compare compare.yaml --out cmp", dir.path().string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  const auto rows = ReadCsv(ReadFile(dir / "cmp/comparison.csv"));
  std::map<std::string, std::string> status;
  for (const auto& row : rows)
    if (row.at("fold") == "all") status[row.at("variant")] = row.at("status");
  EXPECT_EQ(status["good"], "converged");
  EXPECT_EQ(status["no-such-model"], "error");
  EXPECT_EQ(status["one-iteration"], "not_converged");
  EXPECT_EQ(status["bad-option"], "error");
  const std::string md = ReadFile(dir / "cmp/comparison.md");
  EXPECT_NE(md.find("| 1 | good |"), std::string::npos) << md;
  EXPECT_NE(md.find("no-such-model"), std::string::npos);
  EXPECT_NE(md.find("sideways"), std::string::npos) << "the reason is given";
}

// A half-toolface stand (0-180 deg): holding toolface sectors out makes the
// order-5 polynomial extrapolate. It must rank below linear21, with a
// coverage warning.
TEST(Compare, LeaveToolfaceSectorOutRanksOrder5BelowLinear21OnAHalfStand) {
  TempDir dir("half");
  WriteStand(dir, {0, 30, 60, 90, 120, 150, 180});
  WriteFile(dir / "compare.yaml", R"(base: fit.yaml
variants:
  - {name: poly5, set: {model: {plugin: polynomial, options: {order: 5}}}}
  - {name: linear21}
validation: {kind: leave-toolface-sector-out, sector_deg: 60}
)");
  const CompareConfig config = LoadCompareConfig(dir / "compare.yaml");
  const Comparison c = RunComparison(config, test::BuildPlugins(), {2, nullptr});
  ASSERT_EQ(c.ranking.size(), 1u);
  const auto& order = c.ranking[0];
  auto position = [&](const std::string& name) {
    for (size_t i = 0; i < order.size(); ++i)
      if (config.variants[c.outcomes[order[i]].variant].name == name) return i;
    return order.size();
  };
  EXPECT_LT(position("linear21"), position("poly5"));
  const VariantOutcome& poly = c.outcomes[order[position("poly5")]];
  bool input_range = false;
  for (const auto& w : poly.summary.warnings) input_range |= w.kind == "input-range";
  EXPECT_TRUE(input_range) << "the polynomial's inputs leave the fitted range";
  for (const auto& w : c.outcomes[order[position("linear21")]].summary.warnings)
    EXPECT_NE(w.kind, "input-range") << "linear21 has no nonlinear terms to extrapolate";
}

// Positions the tool will be surveyed at (coverage.schedule) that the stand
// never reached are named; those it reached are not.
TEST(Compare, ScheduleOutsideTheStandIsWarnedAbout) {
  TempDir dir("schedule");
  WriteStand(dir, {0, 30, 60, 90, 120, 150, 180});
  WriteFile(dir / "positions.csv", "inc,tf,azi\n45,60,90\n90,270,180\n");
  WriteFile(dir / "compare.yaml", R"(base: fit.yaml
variants: [{name: linear21}]
validation: {kind: none}
coverage: {schedule: positions.csv}
)");
  const CompareConfig config = LoadCompareConfig(dir / "compare.yaml");
  ASSERT_EQ(config.coverage.schedule.size(), 2u);
  const Comparison c = RunComparison(config, test::BuildPlugins(), {1, nullptr});
  std::vector<std::string> kinds;
  for (const auto& w : c.outcomes[0].summary.warnings) kinds.push_back(w.kind);
  ASSERT_EQ(kinds, std::vector<std::string>{"schedule-toolface"});
  const std::string text = c.outcomes[0].summary.warnings[0].text;
  EXPECT_NE(text.find("1 positions of"), std::string::npos) << text;
  EXPECT_NE(text.find("schedule row 2 at 270"), std::string::npos) << text;
  EXPECT_EQ(c.ExitCode(), 0) << "a warning does not unrank";
  // Nothing held out: no validation errors to resample, and the outputs say so.
  EXPECT_FALSE(c.significance[0].assessed);
  EXPECT_NE(c.significance[0].why_not.find("nothing is held out"), std::string::npos) << c.significance[0].why_not;
  EXPECT_FALSE(c.outcomes[0].significance);
  EXPECT_NE(ComparisonMarkdown(c).find("significance: not assessed: nothing is held out"), std::string::npos);
}

TEST(Compare, JobsDoNotChangeTheComparison) {
  TempDir dir("jobs");
  WriteStand(dir);
  WriteFile(dir / "compare.yaml", R"(base: fit.yaml
grid:
  model: [linear21, full-matrix, {plugin: polynomial, options: {order: 3}}]
  solver: [gauss-newton, ceres-lm]
validation: {kind: kfold, k: 4}
)");
  ASSERT_EQ(RunIncal("compare compare.yaml --out one --jobs 1 --quiet", dir.path().string()).exit_code, 0);
  ASSERT_EQ(RunIncal("compare compare.yaml --out two --jobs 2 --quiet", dir.path().string()).exit_code, 0);
  auto without_time = [](std::vector<std::map<std::string, std::string>> rows) {
    for (auto& r : rows) r.erase("time_ms");
    return rows;
  };
  const auto one = without_time(ReadCsv(ReadFile(dir / "one/comparison.csv")));
  EXPECT_EQ(one.size(), 6u * 5u);
  EXPECT_EQ(one, without_time(ReadCsv(ReadFile(dir / "two/comparison.csv"))));
  EXPECT_EQ(one.front().at("variant"), "linear21/gauss-newton");
}

// The founding paper's claim, on configs/paper-comparison.yaml: the joint fit
// is at least as good as the stepwise one on validation azimuth, and within
// 5% (or better) on DEV and RB.
TEST(Compare, PaperComparisonJointIsNoWorseThanStepwise) {
  TempDir dir("paper");
  const auto r = RunIncal("compare '" INCAL_SOURCE_DIR "/configs/paper-comparison.yaml' --out '" + (dir / "out") +
                          "' --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::map<std::string, std::map<std::string, std::string>> summary;
  for (const auto& row : ReadCsv(ReadFile(dir / "out/comparison.csv")))
    if (row.at("fold") == "all") summary[row.at("variant")] = row;
  ASSERT_EQ(summary.size(), 2u);
  auto v = [&](const std::string& variant, const std::string& col) { return std::stod(summary[variant].at(col)); };
  EXPECT_LE(v("joint", "val_rms_azi"), v("stepwise", "val_rms_azi"));
  EXPECT_LE(v("joint", "val_rms_inc"), 1.05 * v("stepwise", "val_rms_inc"));
  EXPECT_LE(v("joint", "val_rms_tf"), 1.05 * v("stepwise", "val_rms_tf"));
}

// The paper-like stand is what its committed simulate config makes, and the
// shipped compare config runs.
TEST(Compare, ShippedConfigsRun) {
  TempDir dir("shipped");
  auto r = RunIncal("simulate '" INCAL_SOURCE_DIR "/configs/paper-stand.yaml' --out '" + (dir / "stand") + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(ReadFile(dir / "stand/stand.csv"), ReadFile(INCAL_SOURCE_DIR "/data/paper-stand/stand.csv"));
  EXPECT_EQ(ReadFile(dir / "stand/truth.yaml"), ReadFile(INCAL_SOURCE_DIR "/data/paper-stand/truth.yaml"));
  r = RunIncal("compare '" INCAL_SOURCE_DIR "/configs/compare.yaml' --out '" + (dir / "cmp") + "' --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto rows = ReadCsv(ReadFile(dir / "cmp/comparison.csv"));
  EXPECT_EQ(rows.size(), 7u * 6u) << "seven variants, five folds and a summary each";
}

// Significance (docs/compare.md): the variant's outcome by name.
const VariantOutcome& Outcome(const Comparison& c, const CompareConfig& config, const std::string& name) {
  for (const auto& o : c.outcomes)
    if (config.variants[o.variant].name == name) return o;
  ADD_FAILURE() << "no variant " << name;
  return c.outcomes.front();
}

TEST(Compare, TwoSolversOnOneModelAreTheSameAsTheBest) {
  TempDir dir("same-solvers");
  WriteStand(dir);
  WriteFile(dir / "compare.yaml", R"(base: fit.yaml
grid: {solver: [gauss-newton, ceres-lm]}
validation: {kind: kfold, k: 4}
)");
  const CompareConfig config = LoadCompareConfig(dir / "compare.yaml");
  const Comparison c = RunComparison(config, test::BuildPlugins(), {2, nullptr});
  ASSERT_TRUE(c.significance[0].assessed) << c.significance[0].why_not;
  EXPECT_EQ(c.significance[0].unit, "station");
  for (const auto& o : c.outcomes) {
    ASSERT_TRUE(o.significance);
    EXPECT_TRUE(o.significance->same_as_best) << config.variants[o.variant].name;
    // The solvers agree to ~1e-9 deg: so does the difference, and its interval.
    EXPECT_LT(std::abs(*o.significance->criterion.value), 1e-7);
  }
}

// The founding paper's stand: the stepwise fit's validation azimuth is worse
// than the joint fit's beyond the bootstrap's interval.
TEST(Compare, StepwiseIsNotTheSameAsJointOnThePaperStand) {
  const CompareConfig config = LoadCompareConfig(INCAL_SOURCE_DIR "/configs/paper-comparison.yaml");
  const Comparison c = RunComparison(config, test::BuildPlugins(), {2, nullptr});
  ASSERT_TRUE(c.significance[0].assessed) << c.significance[0].why_not;
  const VariantOutcome& stepwise = Outcome(c, config, "stepwise");
  ASSERT_TRUE(stepwise.significance);
  EXPECT_FALSE(stepwise.significance->same_as_best);
  EXPECT_GT(*stepwise.significance->criterion.lo, 0) << "the whole interval is worse";
  EXPECT_EQ(config.variants[c.outcomes[*c.significance[0].recommended].variant].name, "joint");
}

// An order-5 polynomial on a sparse stand fits its own stations best but is
// not recommended: linear21 is the same as the best with fewer coefficients,
// or better.
TEST(Compare, AnOverfittingModelIsNotRecommended) {
  TempDir dir("overfit");
  WriteStand(dir, {0, 120, 240});
  WriteFile(dir / "compare.yaml", R"(base: fit.yaml
variants:
  - {name: poly5, set: {model: {plugin: polynomial, options: {order: 5}}}}
  - {name: linear21}
validation: {kind: kfold, k: 4}
)");
  const CompareConfig config = LoadCompareConfig(dir / "compare.yaml");
  const Comparison c = RunComparison(config, test::BuildPlugins(), {2, nullptr});
  const VariantOutcome& poly = Outcome(c, config, "poly5");
  const VariantOutcome& linear = Outcome(c, config, "linear21");
  ASSERT_TRUE(poly.ranked) << poly.not_ranked_reason;
  EXPECT_LT(*poly.summary.Column(RankColumn::kFitRmsAzi), *linear.summary.Column(RankColumn::kFitRmsAzi))
      << "in sample, the polynomial is lowest";
  ASSERT_TRUE(c.significance[0].assessed) << c.significance[0].why_not;
  EXPECT_EQ(config.variants[c.outcomes[*c.significance[0].recommended].variant].name, "linear21")
      << c.significance[0].reason;
  EXPECT_FALSE(poly.significance->recommended);
}

// Whole positions held out: the folds are resampled, not the stations; and
// the same seed gives the same intervals.
TEST(Compare, LeavePositionsOutResamplesFoldsReproducibly) {
  TempDir dir("by-fold");
  WriteStand(dir);
  WriteFile(dir / "compare.yaml", R"(base: fit.yaml
variants: [{name: linear21}, {name: full-matrix, set: {model: full-matrix}}]
validation: {kind: leave-one-inclination-out}
significance: {resamples: 500, seed: 7}
)");
  const CompareConfig config = LoadCompareConfig(dir / "compare.yaml");
  const Comparison a = RunComparison(config, test::BuildPlugins(), {2, nullptr});
  const Comparison b = RunComparison(config, test::BuildPlugins(), {1, nullptr});
  ASSERT_TRUE(a.significance[0].assessed) << a.significance[0].why_not;
  EXPECT_EQ(a.significance[0].unit, "fold");
  EXPECT_EQ(a.significance[0].units, 7u) << "seven stand inclinations";
  for (size_t k = 0; k < a.outcomes.size(); ++k) {
    EXPECT_EQ(a.outcomes[k].significance->criterion.lo, b.outcomes[k].significance->criterion.lo);
    EXPECT_EQ(a.outcomes[k].significance->criterion.hi, b.outcomes[k].significance->criterion.hi);
  }
}

TEST(Compare, ConfigErrorsNameTheKey) {
  TempDir dir("errors");
  WriteStand(dir);
  const struct {
    const char* yaml;
    const char* expect;
  } cases[] = {
      {"base: fit.yaml\nvariants: [{name: a}]\nvalidaton: {kind: none}\n", "validaton"},
      {"base: fit.yaml\nvariants: [{name: a, set: {dataset.path: x.csv}}]\n", "variants[0].set.dataset.path"},
      {"base: fit.yaml\nvariants: [{name: a}, {name: a}]\n", "a second variant named 'a'"},
      {"base: fit.yaml\nvariants: [{name: a}]\nvalidation: {kind: kfold, k: 1}\n", "validation.k"},
      {"base: fit.yaml\nvariants: [{name: a}]\nvalidation: {kind: kfold, sector_deg: 30}\n", "validation.sector_deg"},
      {"base: fit.yaml\nvariants: [{name: a}]\nvalidation: {kind: leave-group-out}\n", "validation.column"},
      {"base: fit.yaml\nvariants: [{name: a}]\nrank_by: speed\n", "rank_by"},
      {"base: fit.yaml\n", "variants: missing"},
      {"base: missing.yaml\nvariants: [{name: a}]\n", "missing.yaml"},
      {"base: fit.yaml\nvariants: [{name: a}]\nsignificance: {resamples: 10}\n",
       "significance.resamples: expected 0 (no bootstrap) or 100 to 1000000, got 10"},
      {"base: fit.yaml\nvariants: [{name: a}]\nsignificance: {level: 1.5}\n", "significance.level"},
      {"base: fit.yaml\nvariants: [{name: a}]\nsignificance: {seed: -1}\n", "significance.seed"},
      {"base: fit.yaml\nvariants: [{name: a}]\nsignificance: {negligible_deg: -1}\n", "significance.negligible_deg"},
      {"base: fit.yaml\nvariants: [{name: a}]\nsignificance: {resample: 100}\n", "significance.resample: unknown key; did you mean 'resamples'"},
  };
  for (const auto& c : cases) {
    WriteFile(dir / "compare.yaml", c.yaml);
    const auto r = RunIncal("compare compare.yaml --out cmp", dir.path().string());
    EXPECT_EQ(r.exit_code, 2) << c.yaml << r.output;
    EXPECT_NE(r.output.find(c.expect), std::string::npos) << c.yaml << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir / "cmp")) << "nothing written on a config error";
  }
  // Holdout validation (the default) with a base that holds nothing out.
  std::string none = test::kStandFitConfig;
  none.replace(none.find("{holdout: {every: 5}}"), 21, "{holdout: none}");
  WriteFile(dir / "none.yaml", none);
  WriteFile(dir / "compare.yaml", "base: none.yaml\nvariants: [{name: a}]\n");
  auto r = RunIncal("compare compare.yaml --out cmp", dir.path().string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("evaluation.holdout, which is none"), std::string::npos) << r.output;
  r = RunIncal("compare compare.yaml --out cmp --set validation.kind=kfold", dir.path().string());
  EXPECT_EQ(r.exit_code, 0) << "--set overrides the compare config: " << r.output;
  // A leave-group-out column the dataset lacks is a data error (exit 3).
  WriteFile(dir / "compare.yaml", "base: fit.yaml\nvariants: [{name: a}]\nvalidation: {leave-group-out: {column: run}}\n");
  r = RunIncal("compare compare.yaml --out cmp3", dir.path().string());
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("'run'"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace incal
