// report.html of a fit and of a comparison: self-contained, one plot element
// per plot, tables present, and (when Chromium is installed) rendered by a
// real browser.
#include <cstdlib>
#include <filesystem>

#include <gtest/gtest.h>

#include "base/number_text.h"
#include "outputs/svg_plot.h"
#include "test_support.h"

namespace incal {
namespace {

using test::ReadFile;
using test::RunIncal;
using test::TempDir;
using test::WriteFile;

size_t Count(const std::string& s, const std::string& what) {
  size_t n = 0;
  for (size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + what.size())) ++n;
  return n;
}

// Structure every report shares: self-contained, balanced, each plot one
// <figure class="plot"> holding exactly one <svg>.
void ExpectSelfContained(const std::string& html, size_t plots) {
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(html.find("</html>"), std::string::npos);
  EXPECT_EQ(Count(html, "<figure class=\"plot\""), plots);
  EXPECT_EQ(Count(html, "<svg "), plots);
  EXPECT_EQ(Count(html, "</svg>"), plots);
  EXPECT_EQ(Count(html, "<table"), Count(html, "</table>"));
  EXPECT_GE(Count(html, "<table"), 1u);
  // No network, no scripts, no external files: the only URL is SVG's namespace.
  for (const char* banned : {"<script", "<link", "src=", "href=", "url(", "@import"})
    EXPECT_EQ(html.find(banned), std::string::npos) << banned;
  EXPECT_EQ(Count(html, "http"), Count(html, "xmlns=\"http://www.w3.org/2000/svg\"")) << "no other URLs";
}

std::string Chromium() {
  for (const char* p : {"/usr/bin/chromium", "/usr/bin/chromium-browser"})
    if (std::filesystem::exists(p)) return p;
  return "";
}

// Headless Chromium parses the page (the DOM it serialises holds every plot
// as an SVG element) and renders it to a PNG.
void ExpectRendersInChromium(const std::string& html_path, size_t plots, const TempDir& dir) {
  const std::string chromium = Chromium();
  if (chromium.empty()) GTEST_SKIP() << "Chromium is not installed (scripts/install-deps.sh installs it)";
  const std::string flags = " --headless --no-sandbox --disable-gpu --hide-scrollbars --user-data-dir='" +
                            (dir / "profile") + "' ";
  const std::string dom = dir / "dom.html", png = dir / "page.png";
  ASSERT_EQ(std::system((chromium + flags + "--dump-dom 'file://" + html_path + "' > '" + dom + "' 2>/dev/null").c_str()), 0);
  const std::string parsed = ReadFile(dom);
  EXPECT_EQ(Count(parsed, "<svg "), plots) << "the browser's DOM holds every plot";
  EXPECT_NE(parsed.find("<table"), std::string::npos);
  ASSERT_EQ(std::system((chromium + flags + "--window-size=1300,2400 --screenshot='" + png + "' 'file://" + html_path +
                         "' > /dev/null 2>&1").c_str()), 0);
  const std::string image = ReadFile(png);
  ASSERT_GT(image.size(), 20000u) << "a rendered page with plots, not a blank one";
  EXPECT_EQ(image.substr(1, 3), "PNG");
}

// A point's hover text given in parts (where, what, value, unit) is the same
// markup as the whole text given as `tip`, escaped where it needs to be.
TEST(HtmlReport, ScatterHoverTextInPartsEqualsWholeText) {
  const std::vector<std::string> where = {"S0001 inc 12.5 tf 90 azi 45", "S0002 (holdout) inc 3", "T<1> & \"q\"",
                                          "ünïcode", std::string(300, 'x')};
  std::vector<svg::PointSeries> parts(2), whole(2);
  for (int k = 0; k < 2; ++k) {
    parts[k].label = whole[k].label = k ? "RB" : "DEV";
    for (size_t i = 0; i < 200; ++i) {
      const double value = std::ldexp(static_cast<double>(i) - 99.5, static_cast<int>(i % 7) - 3);
      svg::Point p;
      p.x = static_cast<double>(i) * 0.37, p.y = value;
      svg::Point q = p;
      p.where = &where[i % where.size()], p.what = k ? ": RB error " : ": <DEV> ", p.value = value,
      p.digits = 3 + static_cast<int>(i % 3), p.unit = " deg";
      q.tip = *p.where + p.what + FormatG(value, p.digits) + p.unit;
      if (i % 50 == 7) p.label = q.label = "flag " + std::to_string(i);
      parts[k].points.push_back(p);
      whole[k].points.push_back(q);
    }
  }
  const std::string a = svg::Scatter("s", "title", "x", "y", parts, 2.0);
  EXPECT_EQ(a, svg::Scatter("s", "title", "x", "y", whole, 2.0));
  EXPECT_NE(a.find("T&lt;1&gt; &amp; &quot;q&quot;"), std::string::npos);
  EXPECT_EQ(a.find("<DEV>"), std::string::npos);
}

TEST(HtmlReport, FitReportIsSelfContainedWithEveryPlot) {
  TempDir dir("fit-html");
  SimulationConfig sim = test::StandConfig("linear21", {}, 11);
  sim.output_dir = dir / "data";
  sim.outliers = 1;  // one mis-set station, labelled on the residual plot
  sim.outlier_tf_deg = 3.0;
  WriteSimulation(sim, Simulate(sim, test::BuildPlugins()));
  WriteFile(dir / "fit.yaml", test::kStandFitConfig);
  // The fit fails because of that station (exit 1), and writes its report.
  ASSERT_EQ(RunIncal("fit fit.yaml --quiet", dir.path().string()).exit_code, 1);
  const std::string html = ReadFile(dir / "out/report.html");
  // Three histograms, error against inclination and toolface, the normalised
  // residuals and the correlation heat map.
  ExpectSelfContained(html, 7);
  for (const char* id : {"hist-inc", "hist-tf", "hist-azi", "err-vs-inc", "err-vs-tf", "normalised-residuals", "correlation"})
    EXPECT_NE(html.find(std::string("id=\"") + id + "\""), std::string::npos) << id;
  EXPECT_NE(html.find("<td>K_Gx</td>"), std::string::npos) << "the coefficient table";
  EXPECT_NE(html.find("<title>S0001"), std::string::npos) << "hovering a point names its station";
  EXPECT_NE(html.find("class=\"flag\""), std::string::npos) << "the mis-set station is labelled";
  ExpectRendersInChromium(dir / "out/report.html", 7, dir);
}

TEST(HtmlReport, ComparisonReportIsSelfContainedWithEveryPlot) {
  TempDir dir("compare-html");
  SimulationConfig sim = test::StandConfig("linear21", {}, 12);
  sim.output_dir = dir / "data";
  WriteSimulation(sim, Simulate(sim, test::BuildPlugins()));
  WriteFile(dir / "fit.yaml", test::kStandFitConfig);
  WriteFile(dir / "compare.yaml", R"(base: fit.yaml
variants:
  - {name: joint <&> "quoted"}
  - {name: stepwise, set: {strategy: stepwise}}
validation: {kind: kfold, k: 3}
)");
  ASSERT_EQ(RunIncal("compare compare.yaml --out cmp --quiet", dir.path().string()).exit_code, 0);
  const std::string html = ReadFile(dir / "cmp/report.html");
  // The differences from the best with their intervals, three overlaid
  // histograms, the per-fold spread and the BIC bars.
  ExpectSelfContained(html, 6);
  EXPECT_NE(html.find("id=\"significance-0\""), std::string::npos);
  EXPECT_NE(html.find("<b>Recommended:</b>"), std::string::npos);
  EXPECT_NE(html.find("joint &lt;&amp;&gt; &quot;quoted&quot;"), std::string::npos) << "names are escaped";
  EXPECT_EQ(html.find("<&>"), std::string::npos);
  EXPECT_NE(html.find("class=\"ranking\""), std::string::npos);
  ExpectRendersInChromium(dir / "cmp/report.html", 6, dir);
}

// history.html: a tool whose magnetometer bias moved by 300 nT between two
// calibrations is flagged, with that coefficient plotted against time.
TEST(HtmlReport, HistoryReportShowsTheFlaggedCoefficientAndRenders) {
  TempDir dir("history-html");
  const Simulation first = Simulate(test::StandConfig("linear21", {}, 5), test::BuildPlugins());
  for (int month = 1; month <= 2; ++month) {
    SimulationConfig sim = test::StandConfig("linear21", {}, 50 + month);
    for (size_t i = 0; i < first.names.size(); ++i) sim.values[first.names[i]] = first.truth[i];
    if (month == 2) sim.values["B_Bx"] += 300.0;
    sim.output_dir = dir / "data";
    WriteSimulation(sim, Simulate(sim, test::BuildPlugins()));
    WriteFile(dir / "fit.yaml", test::kStandFitConfig);
    const std::string out = "m" + std::to_string(month);
    ASSERT_EQ(RunIncal("fit fit.yaml --out " + out + " --quiet --record h.db --set tool.serial=MWD-9 --set tool.date=2026-0" +
                           std::to_string(month) + "-01",
                       dir.path().string())
                  .exit_code,
              0);
  }
  const test::CommandResult r = RunIncal("history h.db --out hist", dir.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("B_Bx: drift +"), std::string::npos) << r.output;
  const std::string html = ReadFile(dir / "hist/history.html");
  // One tool: each of its coefficients against time, and the fleet's spread of each.
  const size_t plots = 2 * first.names.size();
  ExpectSelfContained(html, plots);
  EXPECT_NE(html.find("MWD-9: B_Bx"), std::string::npos);
  EXPECT_NE(html.find("linear21 B_Bx: the fleet by month"), std::string::npos);
  EXPECT_NE(html.find(">drift</text>"), std::string::npos) << "the flagged calibration is marked";
  EXPECT_NE(html.find(">2026-01-"), std::string::npos) << "the time axis is ticked with dates";
  ExpectRendersInChromium(dir / "hist/history.html", plots, dir);
}

}  // namespace
}  // namespace incal
