// What a fit writes (formats.md, "Outputs of a fit"): coefficients.yaml,
// report.json, stations.csv, all committed atomically, and the summary
// printed on stdout.
#ifndef INCAL_FIT_OUTPUTS_H_
#define INCAL_FIT_OUTPUTS_H_

#include <string>
#include <vector>

#include "incal/coefficients_file.h"
#include "incal/fit.h"

namespace incal {

// One row per station. With `holdout`, a split column; with stand angles in
// the data, *_ref and d_* columns. Undefined angles are empty fields.
std::string StationsCsv(const Dataset& data, const StationResults& results, const std::vector<bool>* holdout);

CoefficientsFile ToCoefficientsFile(const FitResult& result);
std::string ReportJson(const FitResult& result);
// Before/after table of angle statistics and the fit's status.
std::string SummaryText(const FitResult& result);

void WriteFitOutputs(const FitResult& result, const std::string& dir);

}  // namespace incal

#endif  // INCAL_FIT_OUTPUTS_H_
