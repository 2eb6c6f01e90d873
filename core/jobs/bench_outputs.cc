// bench.json, bench.md and bench.html (docs/bench.md).
#include "jobs/bench_outputs.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "base/json_writer.h"
#include "base/number_text.h"
#include "incal/version.h"
#include "io/output_set.h"
#include "jobs/bench.h"
#include "outputs/html_page.h"
#include "outputs/svg_plot.h"

namespace incal {
namespace {

std::string Fmt(const char* format, double v) { return FormatPrintf(format, v); }

// Cells of one scenario, best first: by held-out AZIM ratio (DEV where no
// azimuth), failures last, then by time.
std::vector<const BenchCell*> Leaderboard(const BenchResult& r, const std::string& scenario) {
  std::vector<const BenchCell*> cells;
  for (const auto& c : r.cells)
    if (c.scenario == scenario) cells.push_back(&c);
  // Ratios equal to 1e-6 (the same optimum by another solver) rank by time.
  auto key = [](const BenchCell* c) { return std::round(1e6 * (c->ratio_azi > 0 ? c->ratio_azi : c->ratio_inc)); };
  std::stable_sort(cells.begin(), cells.end(), [&](const BenchCell* a, const BenchCell* b) {
    const bool fa = a->converged != a->tools, fb = b->converged != b->tools;
    if (fa != fb) return fb;
    if (key(a) != key(b)) return key(a) < key(b);
    return a->median_ms < b->median_ms;
  });
  return cells;
}

}  // namespace

namespace {
void WriteBenchJson(JsonWriter& j, const BenchResult& r) {
  j.BeginObject();
  j.Key("incal_version").Value(INCAL_VERSION).Key("suite").Value(r.suite.path);
  j.Key("machine").Value(r.machine).Key("date").Value(r.date).Key("commit").Value(r.commit);
  j.Key("command").Value(r.command).Key("quick").Value(r.quick);
  j.Key("tools").Value(r.quick ? r.suite.quick_tools : r.suite.tools).Key("seconds").Value(r.seconds);
  j.Key("scenarios").BeginArray();
  for (const auto& s : r.suite.scenarios)
    j.BeginObject().Key("name").Value(s.name).Key("description").Value(s.description)
        .Key("truth_model").Value(s.simulation.model.plugin).EndObject();
  j.EndArray();
  j.Key("cells").BeginArray();
  for (const auto& c : r.cells) {
    j.BeginObject().Key("scenario").Value(c.scenario).Key("contestant").Value(c.contestant);
    j.Key("tools").Value(c.tools).Key("converged").Value(c.converged);
    j.Key("convergence_rate").Value(c.tools ? static_cast<double>(c.converged) / c.tools : 0.0);
    j.Key("failures").BeginArray();
    for (const auto& f : c.failures) j.Value(f);
    j.EndArray();
    j.Key("accuracy").BeginObject();
    j.Key("holdout_rms_deg").BeginObject().Key("inc").Value(c.rms_inc).Key("tf").Value(c.rms_tf).Key("azi").Value(c.rms_azi).EndObject();
    j.Key("ratio_to_truth_model").BeginObject().Key("inc").Value(c.ratio_inc).Key("tf").Value(c.ratio_tf)
        .Key("azi").Value(c.ratio_azi).EndObject();
    j.EndObject();
    j.Key("sigmas").BeginObject().Key("comparable").Value(c.comparable);
    if (c.comparable && !c.z.empty()) {
      j.Key("count").Value(c.z.size()).Key("z_mean").Value(c.z_mean).Key("z_std").Value(c.z_std);
      j.Key("share_beyond_3").Value(c.z_beyond3);
    }
    j.EndObject();
    j.Key("efficiency");
    if (c.comparable && c.efficiency > 0) j.Value(c.efficiency);
    else j.Null();
    j.Key("speed").BeginObject().Key("median_ms").Value(c.median_ms).Key("fits_per_s").Value(c.fits_per_s).EndObject();
    j.EndObject();
  }
  j.EndArray();
  j.EndObject();
}
}  // namespace

std::string BenchJson(const BenchResult& r) {
  JsonWriter j;
  WriteBenchJson(j, r);
  return j.str();
}

void BenchJson(const BenchResult& r, JsonSink* sink) {
  JsonWriter j(sink);
  WriteBenchJson(j, r);
}

namespace {

std::string BenchHtml(const BenchResult& r) {
  std::string body = "<h1>incal bench</h1>\n";
  body += "<p>" + svg::Escape(r.suite.path) + " &middot; " + svg::Escape(r.machine) + " &middot; " + r.date +
          " &middot; commit " + svg::Escape(r.commit) + (r.quick ? " &middot; quick" : "") + "</p>\n";
  for (const auto& s : r.suite.scenarios) {
    body += "<h2>" + svg::Escape(s.name) + "</h2>\n<p>" + svg::Escape(s.description) + "</p>\n";
    const auto cells = Leaderboard(r, s.name);
    std::vector<std::vector<std::string>> rows;
    std::vector<svg::Bar> accuracy, time;
    std::vector<svg::Series> z;
    for (const BenchCell* c : cells) {
      rows.push_back({svg::Escape(c->contestant), std::to_string(c->converged) + "/" + std::to_string(c->tools),
                      html::Number(c->ratio_inc), html::Number(c->ratio_tf), html::Number(c->ratio_azi),
                      c->comparable && !c->z.empty() ? html::Number(c->z_mean) : "", 
                      c->comparable && !c->z.empty() ? html::Number(c->z_std) : "",
                      c->comparable && c->efficiency > 0 ? html::Number(c->efficiency) : "",
                      html::Number(c->median_ms), html::Number(c->fits_per_s)});
      const double ratio = c->ratio_azi > 0 ? c->ratio_azi : c->ratio_inc;
      accuracy.push_back({c->contestant, ratio, ratio, ratio, Fmt("%.4g", ratio)});
      time.push_back({c->contestant, c->median_ms, c->median_ms, c->median_ms, Fmt("%.4g ms", c->median_ms)});
      if (c->comparable && !c->z.empty()) z.push_back({c->contestant, c->z});
    }
    body += html::Table("data", {"contestant", "converged", "DEV ratio", "RB ratio", "AZIM ratio", "z mean", "z std",
                                 "efficiency", "median ms", "fits/s"},
                        rows);
    const std::string id = "s" + std::to_string(&s - &r.suite.scenarios[0]);
    body += svg::Bars(id + "-accuracy", "held-out AZIM (DEV without azimuth) RMS / truth model's", "ratio (1 = floor)",
                      accuracy);
    body += svg::Bars(id + "-time", "median fit time", "ms", time);
    if (!z.empty()) body += svg::Histogram(id + "-z", "z = (estimate - truth) / sigma", "z", z, 40, "coefficients");
  }
  return html::Page("incal bench", std::move(body));
}

}  // namespace

std::string BenchMarkdown(const BenchResult& r) {
  std::string s = "# incal bench\n\n";
  s += "Suite `" + r.suite.path + "`, " + std::to_string(r.quick ? r.suite.quick_tools : r.suite.tools) +
       " simulated tools per scenario" + (r.quick ? " (--quick)" : "") + ".\n";
  s += "Machine: " + r.machine + ". Date: " + r.date + ". Commit: " + r.commit + ". Command: `" + r.command + "`.\n\n";
  s += "Ratio: held-out RMS over the truth model's own held-out RMS on the same stations (1 is the floor). "
       "z = (estimate - truth)/sigma over every coefficient and tool, where the contestant's model is the truth's "
       "(z std near 1: honest sigmas). Efficiency: 1 / the mean over coefficients of the estimates' mean square "
       "error about the truth over the truth-model fit's mean reported variance (the Cramer-Rao proxy); 1 is "
       "efficient.\n";
  for (const auto& sc : r.suite.scenarios) {
    s += "\n## " + sc.name + "\n\n" + sc.description + "\n\n";
    s += "| contestant | converged | DEV ratio | RB ratio | AZIM ratio | z mean | z std | \\|z\\|>3 | efficiency | median ms | fits/s |\n";
    s += "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
    for (const BenchCell* c : Leaderboard(r, sc.name)) {
      const bool z = c->comparable && !c->z.empty();
      s += "| " + c->contestant + " | " + std::to_string(c->converged) + "/" + std::to_string(c->tools) + " | " +
           Fmt("%.3f", c->ratio_inc) + " | " + Fmt("%.3f", c->ratio_tf) + " | " + Fmt("%.3f", c->ratio_azi) + " | " +
           (z ? Fmt("%.2f", c->z_mean) : "") + " | " + (z ? Fmt("%.2f", c->z_std) : "") + " | " +
           (z ? Fmt("%.3f", c->z_beyond3) : "") + " | " +
           (c->comparable && c->efficiency > 0 ? Fmt("%.2f", c->efficiency) : "") + " | " + Fmt("%.3g", c->median_ms) +
           " | " + Fmt("%.0f", c->fits_per_s) + " |\n";
    }
    for (const auto& c : r.cells)
      if (c.scenario == sc.name && !c.failures.empty())
        s += "\n" + c.contestant + " failed on " + std::to_string(c.failures.size()) + " tool(s): " + c.failures[0] + "\n";
  }
  return s;
}

void WriteBenchOutputs(const BenchResult& r, const std::string& dir) {
  WriteOutputSet(dir, {{"bench.json", BenchJson(r)}, {"bench.md", BenchMarkdown(r)}, {"bench.html", BenchHtml(r)}},
                 {"bench.json", "bench.md", "bench.html"});
}

}  // namespace incal
