// What `incal design` writes (docs/design.md, "Outputs"): schedule.csv (the
// positions in run order, readable as simulate's and compare's schedule),
// design.json and design.html (predictions, the curve, --compare), and the
// summary it prints. All three files are one output set, written atomically.
#ifndef INCAL_JOBS_DESIGN_OUTPUTS_H_
#define INCAL_JOBS_DESIGN_OUTPUTS_H_

#include <string>
#include <vector>

#include "base/json_writer.h"
#include "jobs/design.h"

namespace incal {

std::string ScheduleCsv(const Design& d, const DesignConfig& c);
std::string DesignJson(const Design& d, const DesignConfig& c);
// The same document handed to a sink, numbers as the doubles themselves.
void DesignJson(const Design& d, const DesignConfig& c, JsonSink* sink);
std::string DesignHtml(const Design& d, const DesignConfig& c);
std::string DesignSummaryText(const Design& d, const DesignConfig& c);

const std::vector<std::string>& DesignOutputNames();
void WriteDesignOutputs(const Design& d, const DesignConfig& c, const std::string& dir);

}  // namespace incal

#endif  // INCAL_JOBS_DESIGN_OUTPUTS_H_
