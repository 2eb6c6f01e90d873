// What a comparison writes (docs/compare.md, "Outputs"): comparison.csv,
// comparison.json, comparison.md and report.html, as one atomic set.
#ifndef INCAL_COMPARE_OUTPUTS_H_
#define INCAL_COMPARE_OUTPUTS_H_

#include <string>
#include <vector>

#include "base/json_writer.h"
#include "jobs/compare.h"

namespace incal {

// The columns of comparison.csv, in order.
const std::vector<std::string>& ComparisonColumns();
std::string ComparisonCsv(const Comparison& c);
std::string ComparisonJson(const Comparison& c);
// The same document handed to a sink, numbers as the doubles themselves.
void ComparisonJson(const Comparison& c, JsonSink* sink);
std::string ComparisonMarkdown(const Comparison& c);
// The ranked table printed on stdout (one block per dataset).
std::string ComparisonSummaryText(const Comparison& c);

std::vector<std::string> ComparisonOutputNames();
void WriteComparisonOutputs(const Comparison& c, const std::string& dir);

}  // namespace incal

#endif  // INCAL_COMPARE_OUTPUTS_H_
