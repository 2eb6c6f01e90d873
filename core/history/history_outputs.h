// What `incal history` writes (docs/history.md): a text summary for the
// terminal, history.csv (a row per calibration and coefficient),
// history.json and history.html (per tool the flagged coefficients against
// time with sigma bars, and a fleet table).
#ifndef INCAL_HISTORY_OUTPUTS_H_
#define INCAL_HISTORY_OUTPUTS_H_

#include <string>
#include <vector>

#include "history/drift.h"
#include "io/output_set.h"

namespace incal {

std::string HistorySummaryText(const std::vector<ToolHistory>& tools);
std::string HistoryCsv(const std::vector<ToolHistory>& tools);
std::string HistoryJson(const std::vector<ToolHistory>& tools, const DriftOptions& options);
std::string HistoryHtml(const std::vector<ToolHistory>& tools, const DriftOptions& options);
std::vector<OutputFile> HistoryOutputs(const std::vector<ToolHistory>& tools, const DriftOptions& options);

}  // namespace incal

#endif  // INCAL_HISTORY_OUTPUTS_H_
