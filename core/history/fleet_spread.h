// The fleet's spread of each coefficient over time (docs/history.md): per
// model and coefficient, per calendar month of calibration, how many tools
// were calibrated and the mean, standard deviation, least and largest
// value among them. A sensor type whose biases widen from month to month,
// or a stand whose tools all moved together, shows here and not in any
// one tool's history.
#ifndef INCAL_FLEET_SPREAD_H_
#define INCAL_FLEET_SPREAD_H_

#include <string>
#include <vector>

#include "history/drift.h"

namespace incal {

struct MonthSpread {
  std::string month;  // "2026-03"
  size_t n = 0;       // calibrations that month (a tool calibrated twice counts twice)
  double mean = 0, std = 0, min = 0, max = 0;  // std: n - 1 (0 for one calibration)
};

struct CoefficientSpread {
  std::string model, name, unit;
  std::vector<MonthSpread> months;  // in time order
};

// In model, then the model's coefficient order, then month order.
std::vector<CoefficientSpread> FleetSpread(const std::vector<ToolHistory>& tools);

}  // namespace incal

#endif  // INCAL_FLEET_SPREAD_H_
