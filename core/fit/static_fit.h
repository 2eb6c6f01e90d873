// dataset.static: a time series becomes stations (its still intervals)
// before the fit (docs/formats.md, "dataset.static").
#ifndef INCAL_FIT_STATIC_FIT_H_
#define INCAL_FIT_STATIC_FIT_H_

#include "data/dataset.h"
#include "fit/fit.h"
#include "fit/fit_config.h"
#include "plugin_host/plugin_registry.h"

namespace incal {

// Finds the still intervals of a time series and fits their stations; with
// an automatic threshold, each candidate threshold is fitted and the lowest
// cost per residual wins (static_intervals.h).
FitResult FitTimeSeries(const FitConfig& config, const PluginRegistry& plugins, const Dataset& series);

}  // namespace incal

#endif  // INCAL_FIT_STATIC_FIT_H_
