// What `incal bench` writes (docs/bench.md, "Outputs"): bench.json,
// bench.md (leaderboards) and bench.html, one atomic set.
#ifndef INCAL_JOBS_BENCH_OUTPUTS_H_
#define INCAL_JOBS_BENCH_OUTPUTS_H_

#include <string>

#include "base/json_writer.h"
#include "jobs/bench.h"

namespace incal {

// bench.json, bench.md and bench.html, one atomic set.
void WriteBenchOutputs(const BenchResult& r, const std::string& dir);
std::string BenchMarkdown(const BenchResult& r);
std::string BenchJson(const BenchResult& r);
// The same document handed to a sink, numbers as the doubles themselves.
void BenchJson(const BenchResult& r, JsonSink* sink);

}  // namespace incal

#endif  // INCAL_JOBS_BENCH_OUTPUTS_H_
