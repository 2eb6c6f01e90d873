// stations.csv as columns of numbers rather than text, for callers that
// take the numbers themselves (the Python module's DataFrames): the same
// columns in the same order, each value the double the CSV prints (to its
// precision), NaN where the CSV leaves a cell empty.
#ifndef INCAL_STATION_COLUMNS_H_
#define INCAL_STATION_COLUMNS_H_

#include <string>
#include <vector>

#include "fit/fit.h"

namespace incal {

struct StationColumns {
  std::vector<std::string> station;  // the first column
  std::vector<std::string> split;    // "fit" | "holdout"; empty without a fit
  std::vector<std::string> names;    // the numeric columns, in stations.csv's order
  std::vector<std::vector<double>> values;  // one per name, a value per station
};

// `fit`: a fit's result (with its split, "before" errors and normalised
// residuals), or null for apply's columns.
StationColumns StationsAsColumns(const Dataset& data, const StationResults& results, const FitResult* fit);

}  // namespace incal

#endif  // INCAL_STATION_COLUMNS_H_
