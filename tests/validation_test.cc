// Validation schemes (jobs/validation.h): k-fold deals every station into
// one fold, the leave-position-out kinds group by stand position, and
// leave-group-out uses the named column.
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "base/errors.h"
#include "fit/validation.h"
#include "test_support.h"

namespace incal {
namespace {

using test::ReadFile;
using test::StandDataset;
using test::TempDir;
using test::WriteFile;
using test::WriteStand;

TEST(Validation, KFoldDealsEveryStationIntoExactlyOneFold) {
  TempDir dir("kfold");
  const Dataset d = StandDataset(dir);
  ValidationSpec v;
  v.kind = ValidationKind::kKFold;
  v.k = 6;
  const std::vector<Fold> folds = MakeFolds(v, d, {}, "(test)");
  ASSERT_EQ(folds.size(), 6u);
  std::vector<int> seen(d.size(), 0);
  for (const auto& f : folds) {
    EXPECT_NEAR(static_cast<double>(f.count()), d.size() / 6.0, 1.0) << f.name;
    for (size_t s = 0; s < d.size(); ++s) seen[s] += f.validation[s];
  }
  for (size_t s = 0; s < d.size(); ++s) EXPECT_EQ(seen[s], 1) << d.station[s];
  v.seed = 2;
  EXPECT_NE(MakeFolds(v, d, {}, "(test)")[0].validation, folds[0].validation) << "the seed shuffles";
  v.k = static_cast<long>(d.size()) + 1;
  EXPECT_THROW(MakeFolds(v, d, {}, "(test)"), ConfigError);
}

TEST(Validation, LeavePositionOutKindsGroupByStandPosition) {
  TempDir dir("positions");
  const Dataset d = StandDataset(dir);
  ValidationSpec v;
  v.kind = ValidationKind::kLeaveOneInclinationOut;
  std::vector<Fold> folds = MakeFolds(v, d, {}, "(test)");
  ASSERT_EQ(folds.size(), 7u);  // the example grid's seven inclinations
  std::set<double> inclinations;
  for (const auto& f : folds) {
    std::set<double> in_fold;
    for (size_t s = 0; s < d.size(); ++s)
      if (f.validation[s]) in_fold.insert(d.angles[s].inc_deg);
    ASSERT_EQ(in_fold.size(), 1u) << f.name;
    EXPECT_EQ(f.name, "inc " + std::to_string(static_cast<int>(*in_fold.begin())));  // whole degrees here
    inclinations.insert(*in_fold.begin());
  }
  EXPECT_EQ(inclinations.size(), 7u);

  v.kind = ValidationKind::kLeaveToolfaceSectorOut;
  v.sector_deg = 90;
  folds = MakeFolds(v, d, {}, "(test)");
  ASSERT_EQ(folds.size(), 4u);
  EXPECT_EQ(folds[0].name, "tf 0-90");
  EXPECT_EQ(folds[3].name, "tf 270-360");
  for (size_t k = 0; k < folds.size(); ++k)
    for (size_t s = 0; s < d.size(); ++s)
      EXPECT_EQ(folds[k].validation[s], static_cast<size_t>(d.angles[s].tf_deg / 90) == k) << d.station[s];
}

TEST(Validation, LeaveGroupOutUsesTheNamedColumn) {
  TempDir dir("groups");
  WriteStand(dir);
  // Add a run column: the first half of the rows run A, the rest run B.
  std::istringstream in(ReadFile(dir / "data/stand.csv"));
  std::string line, out;
  for (size_t i = 0; std::getline(in, line); ++i)
    out += line + (i == 0 ? ",run\n" : i <= 112 ? ",A\n" : ",B\n");
  WriteFile(dir / "data/runs.csv", out);
  DatasetSpec spec;
  spec.path = dir / "data/runs.csv";
  spec.text_columns = {"run"};
  const Dataset d = ReadDataset(spec, {});
  ValidationSpec v;
  v.kind = ValidationKind::kLeaveGroupOut;
  v.column = "run";
  const std::vector<Fold> folds = MakeFolds(v, d, {}, "(test)");
  ASSERT_EQ(folds.size(), 2u);
  EXPECT_EQ(folds[0].name, "run A");
  EXPECT_EQ(folds[0].count(), 112u);
  EXPECT_EQ(folds[1].count(), d.size() - 112);
  spec.text_columns = {"tool_run"};
  try {
    ReadDataset(spec, {});
    FAIL() << "a missing group column is an error";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("missing column 'tool_run'"), std::string::npos) << e.what();
  }
}

// The numbers of each fold are those of a plain fit with that fold held out
// (the same Fit, read from the file as `incal fit` reads it).

}  // namespace
}  // namespace incal
