// The order to run a schedule's positions in (docs/design.md, "Order"): the
// cheapest path through them under a cost per change of each stand axis,
// by nearest neighbour from every start and then 2-opt. Temperatures, when
// given, are run one after another (lowest first): a soak costs more than
// any stand move, so each temperature's positions are routed on their own.
#ifndef INCAL_JOBS_STAND_ROUTE_H_
#define INCAL_JOBS_STAND_ROUTE_H_

#include <vector>

#include "geometry/geometry.h"
#include "jobs/design_config.h"

namespace incal {

// The cost of going from a to b: each axis that changes costs its
// AxisCosts entry, plus 1e-6 of that per degree moved (of two paths that
// change the same axes, the shorter moves go first).
double ChangeCost(const StandAngles& a, const StandAngles& b, const AxisCosts& costs);

// Indices of `at` in run order; temp_c empty or one per position.
std::vector<size_t> RoutePositions(const std::vector<StandAngles>& at, const std::vector<double>& temp_c,
                                   const AxisCosts& costs);

// The summed ChangeCost along `order` (temperature changes cost nothing here).
double PathCost(const std::vector<StandAngles>& at, const std::vector<size_t>& order, const AxisCosts& costs);

}  // namespace incal

#endif  // INCAL_JOBS_STAND_ROUTE_H_
