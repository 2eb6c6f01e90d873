// StationsAsColumns against stations.csv, cell for cell: the same columns in
// the same order, an empty cell where the value is NaN, and otherwise the
// value printed at the CSV's precision is the cell. For a fit of both
// triads, apply's columns, a magnetometer alone and a fit without stand
// angles.
#include <cctype>
#include <cmath>
#include <cstdio>
#include <sstream>

#include <gtest/gtest.h>

#include "outputs/fit_outputs.h"
#include "outputs/station_columns.h"
#include "test_support.h"

namespace incal {
namespace {

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> f;
  for (size_t start = 0, comma;; start = comma + 1) {
    comma = line.find(',', start);
    f.push_back(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) return f;
  }
}

// The precision stations.csv prints a column with (docs/formats.md).
std::string Printed(const std::string& column, double v) {
  char buf[64];
  if (column == "tf_azi_excluded") return v == 1 ? "1" : "0";
  const bool ten = (column.size() == 2 && std::isupper(static_cast<unsigned char>(column[0]))) ||  // Gx ... Bz
                   column == "g_total" || column == "b_total";
  const int precision = column.rfind("res_", 0) == 0 ? 4 : ten ? 10 : 9;
  std::snprintf(buf, sizeof buf, "%.*g", precision, v);
  return buf;
}

void ExpectColumnsAreTheCsv(const Dataset& d, const StationResults& r, const FitResult* fit) {
  const StationColumns c = StationsAsColumns(d, r, fit);
  std::istringstream csv(StationsCsv(d, r, fit));
  std::string line;
  ASSERT_TRUE(std::getline(csv, line));
  const std::vector<std::string> header = SplitCsvLine(line);
  const size_t first = fit ? 2 : 1;
  ASSERT_EQ(header.size(), first + c.names.size());
  for (size_t k = 0; k < c.names.size(); ++k) EXPECT_EQ(header[first + k], c.names[k]);
  for (size_t s = 0; std::getline(csv, line); ++s) {
    ASSERT_LT(s, d.size());
    const std::vector<std::string> cells = SplitCsvLine(line);
    ASSERT_EQ(cells.size(), header.size()) << line;
    EXPECT_EQ(cells[0], c.station[s]);
    if (fit) {
      EXPECT_EQ(cells[1], c.split[s]);
    }
    for (size_t k = 0; k < c.names.size(); ++k) {
      const double v = c.values[k][s];
      const std::string& cell = cells[first + k];
      if (std::isnan(v))
        EXPECT_EQ(cell, "") << c.names[k] << " station " << s;
      else
        EXPECT_EQ(cell, Printed(c.names[k], v)) << c.names[k] << " station " << s;
    }
  }
}

FitResult FitStand(const Dataset& data, ObjectiveKind objective = ObjectiveKind::kReference) {
  SimulationConfig sc = test::StandConfig("linear21", {}, 31);
  FitConfig fc = test::FitConfigFor(sc);
  fc.objective.kind = objective;
  fc.holdout.kind = HoldoutSpec::kEvery;
  fc.holdout.every = 5;
  FitResult r = Fit(fc, test::BuildPlugins(), std::make_shared<Dataset>(data));
  EXPECT_EQ(r.status, FitStatus::kConverged) << r.status_message;
  return r;
}

TEST(StationColumns, AreStationsCsvCellForCell) {
  const Simulation sim = Simulate(test::StandConfig("linear21", {}, 31), test::BuildPlugins());
  const FitResult fit = FitStand(sim.data);
  ExpectColumnsAreTheCsv(*fit.data, fit.evaluation.after, &fit);
  ExpectColumnsAreTheCsv(*fit.data, fit.evaluation.after, nullptr);  // apply's columns

  Dataset magnetometer = sim.data;  // a magnetometer alone
  magnetometer.has_gravity = false;
  magnetometer.raw_g.clear();
  const FitResult m = FitStand(magnetometer);
  ExpectColumnsAreTheCsv(*m.data, m.evaluation.after, &m);

  Dataset no_angles = sim.data;  // reference-free
  no_angles.has_angles = false;
  no_angles.angles.clear();
  const FitResult i = FitStand(no_angles, ObjectiveKind::kInvariant);
  ExpectColumnsAreTheCsv(*i.data, i.evaluation.after, &i);
}

}  // namespace
}  // namespace incal
