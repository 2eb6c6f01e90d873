// What `incal history` writes (docs/history.md): a text summary for the
// terminal, history.csv (a row per calibration and coefficient), fleet.csv
// (the fleet's spread of each coefficient by month), history.json and
// history.html (coefficients against time with sigma bands and the flags
// marked, a fleet table, the fleet's spread).
#ifndef INCAL_HISTORY_OUTPUTS_H_
#define INCAL_HISTORY_OUTPUTS_H_

#include <string>
#include <vector>

#include "history/drift.h"
#include "history/fleet_spread.h"
#include "io/output_set.h"

namespace incal {

std::string HistorySummaryText(const std::vector<ToolHistory>& tools);
std::string HistoryCsv(const std::vector<ToolHistory>& tools);
std::string FleetCsv(const std::vector<CoefficientSpread>& fleet);
std::string HistoryJson(const std::vector<ToolHistory>& tools, const std::vector<CoefficientSpread>& fleet,
                        const DriftOptions& options);
// Every coefficient of each tool is plotted when there are at most this
// many tools; beyond, the flagged coefficients of the flagged tools.
constexpr size_t kToolsPlottedInFull = 10;
std::string HistoryHtml(const std::vector<ToolHistory>& tools, const std::vector<CoefficientSpread>& fleet,
                        const DriftOptions& options);
// history.csv, fleet.csv, history.json and history.html.
std::vector<OutputFile> HistoryOutputs(const std::vector<ToolHistory>& tools, const DriftOptions& options);
const std::vector<std::string>& HistoryOutputNames();

}  // namespace incal

#endif  // INCAL_HISTORY_OUTPUTS_H_
