// The rate triad's time-series fit in the fit's outputs: motions.csv and
// report.json's "rate_series" (docs/formats.md).
#ifndef INCAL_OUTPUTS_RATE_SERIES_OUTPUTS_H_
#define INCAL_OUTPUTS_RATE_SERIES_OUTPUTS_H_

#include <string>

#include "base/json_writer.h"
#include "fit/rate_series_fit.h"

namespace incal {

// motions.csv: one row per motion between consecutive still intervals.
std::string RateMotionsCsv(const RateSeriesResult& r);
// report.json's "rate_series" object.
void WriteRateSeriesJson(JsonWriter& j, const RateSeriesResult& r);
// One line of the fit's summary.
std::string RateSeriesSummaryLine(const RateSeriesResult& r);

}  // namespace incal

#endif  // INCAL_OUTPUTS_RATE_SERIES_OUTPUTS_H_
