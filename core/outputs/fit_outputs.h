// What a fit writes (docs/formats.md, "Outputs of a fit"): coefficients.yaml,
// report.json, stations.csv and report.html, all committed atomically, and
// the summary printed on stdout.
#ifndef INCAL_FIT_OUTPUTS_H_
#define INCAL_FIT_OUTPUTS_H_

#include <functional>
#include <string>
#include <vector>

#include "base/json_writer.h"
#include "fit/fit.h"
#include "io/output_set.h"
#include "outputs/coefficients_file.h"
#include "outputs/fit_summary_text.h"

namespace incal {

// stations.csv's column names, in order (`fit`: a fit's, with its split,
// "before" errors and normalised residuals; otherwise apply's).
std::vector<std::string> StationsCsvColumns(const Dataset& data, bool fit);
// One row per station (docs/formats.md, "stations.csv"). With `fit`, also
// the split, the "before" angle errors and the normalised residuals.
std::string StationsCsv(const Dataset& data, const StationResults& results, const FitResult* fit);
// The same handed to `sink` a block of rows at a time (never held whole),
// formatted on `threads` threads (the same text for any number).
void WriteStationsCsv(const Dataset& data, const StationResults& results, const FitResult* fit,
                      const std::function<void(const std::string&)>& sink, size_t block_rows = 4096,
                      int threads = 1);

CoefficientsFile ToCoefficientsFile(const FitResult& result);
std::string ReportJson(const FitResult& result);
// The same document handed to a sink, numbers as the doubles themselves.
void ReportJson(const FitResult& result, JsonSink* sink);

// The names a fit's output directory may hold (it is replaced as a whole).
std::vector<std::string> FitOutputNames();
// Writes the four outputs as one set (output_set.h): `dir` then holds the
// previous complete set or this one, never a mix. OutputError on failure.
// `threads`: for formatting stations.csv; `extra`: more files of the same
// set (the certificate's), named in FitOutputNames. Returns the SHA-256
// (hex) of the set's manifest.
std::string WriteFitOutputs(const FitResult& result, const std::string& dir,
                            Durability durability = Durability::kSyncEach, int threads = 1,
                            std::vector<OutputFile> extra = {});

}  // namespace incal

#endif  // INCAL_FIT_OUTPUTS_H_
