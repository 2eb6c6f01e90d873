#include "history/history_outputs.h"

#include <cmath>
#include <cstdio>

#include "base/csv_text.h"
#include "base/json_writer.h"
#include "outputs/html_page.h"
#include "outputs/svg_plot.h"

namespace incal {

namespace {

using svg::Escape;
using svg::PointSeries;
using svg::Scatter;

std::string G(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string Optional(const std::optional<double>& v) { return v ? G(*v) : ""; }

size_t Flagged(const std::vector<ToolHistory>& tools) {
  size_t n = 0;
  for (const auto& t : tools) n += t.flagged() ? 1 : 0;
  return n;
}

}  // namespace

std::string HistorySummaryText(const std::vector<ToolHistory>& tools) {
  std::string s;
  size_t overdue = 0;
  for (const auto& t : tools) {
    const CalibrationRecord& last = t.calibrations.back();
    s += (t.serial.empty() ? std::string("(no serial)") : t.serial) + ": " + std::to_string(t.calibrations.size()) +
         " calibration(s), last " + last.calibrated_at + " (" + last.status + ")" + (t.overdue ? ", OVERDUE" : "") +
         "\n";
    for (const auto& f : t.flags) s += "  " + f + "\n";
    overdue += t.overdue ? 1 : 0;
  }
  s += std::to_string(tools.size()) + " tool(s), " + std::to_string(Flagged(tools)) + " with drift flags, " +
       std::to_string(overdue) + " overdue\n";
  return s;
}

std::string HistoryCsv(const std::vector<ToolHistory>& tools) {
  std::string s = "serial,calibrated_at,manifest_sha256,status,coefficient,value,sigma,unit,change,change_sigma,limit,drift,trend\n";
  for (const auto& t : tools)
    for (size_t i = 0; i < t.calibrations.size(); ++i) {
      const CalibrationRecord& c = t.calibrations[i];
      for (const auto& k : c.coefficients) {
        const CoefficientChange* ch = nullptr;
        for (const auto& x : t.changes[i])
          if (x.name == k.name) ch = &x;
        s += CsvText(t.serial) + "," + c.calibrated_at + "," + c.manifest_sha256 + "," + c.status + "," +
             CsvText(k.name) + "," + G(k.value) + "," + Optional(k.sigma) + "," + CsvText(k.unit) + ",";
        if (ch)
          s += G(ch->change) + "," + Optional(ch->sigma) + "," + (std::isnan(ch->limit) ? "" : G(ch->limit)) + "," +
               (ch->drift ? "1" : "0") + "," + (ch->trend ? "1" : "0");
        else
          s += ",,,,";
        s += "\n";
      }
    }
  return s;
}

std::string HistoryJson(const std::vector<ToolHistory>& tools, const DriftOptions& o) {
  JsonWriter j;
  j.BeginObject().Key("k_sigma").Value(o.k_sigma).Key("trend_calibrations").Value(o.trend_calibrations);
  j.Key("overdue_days").Value(o.overdue_days).Key("tools").BeginArray();
  for (const auto& t : tools) {
    j.BeginObject().Key("serial").Value(t.serial).Key("overdue").Value(t.overdue).Key("flags").BeginArray();
    for (const auto& f : t.flags) j.Value(f);
    j.EndArray().Key("calibrations").BeginArray();
    for (size_t i = 0; i < t.calibrations.size(); ++i) {
      const CalibrationRecord& c = t.calibrations[i];
      j.BeginObject().Key("calibrated_at").Value(c.calibrated_at).Key("manifest_sha256").Value(c.manifest_sha256);
      j.Key("status").Value(c.status).Key("model").Value(c.model).Key("output_dir").Value(c.output_dir);
      j.Key("dev_rms").Value(c.dev_rms).Key("rb_rms").Value(c.rb_rms).Key("azim_rms").Value(c.azim_rms);
      j.Key("certificate").Value(c.certificate).Key("changes").BeginArray();
      for (const auto& ch : t.changes[i]) {
        j.BeginObject().Key("name").Value(ch.name).Key("value").ExactValue(ch.value).Key("change").ExactValue(ch.change);
        j.Key("sigma").Value(ch.sigma).Key("limit").Value(std::isnan(ch.limit) ? std::optional<double>() : ch.limit);
        j.Key("drift").Value(ch.drift).Key("trend").Value(ch.trend).EndObject();
      }
      j.EndArray().EndObject();
    }
    j.EndArray().EndObject();
  }
  j.EndArray().EndObject();
  return j.str() + "\n";
}

std::string HistoryHtml(const std::vector<ToolHistory>& tools, const DriftOptions& o) {
  std::vector<std::vector<std::string>> rows;
  for (const auto& t : tools)
    rows.push_back({Escape(t.serial), std::to_string(t.calibrations.size()), Escape(t.calibrations.back().calibrated_at),
                    t.overdue ? "overdue" : "", std::to_string(t.flags.size())});
  std::string body = "<h1>Calibration history</h1><p>" + std::to_string(tools.size()) + " tools, " +
                     std::to_string(Flagged(tools)) + " with drift flags (a change beyond " + html::Number(o.k_sigma) +
                     " combined sigmas and beyond its physical limit).</p>";
  body += html::Table("fleet", {"tool", "calibrations", "last", "overdue", "flags"}, rows);
  for (const auto& t : tools) {
    if (!t.flagged()) continue;
    body += "<h2>" + Escape(t.serial) + "</h2><ul>";
    for (const auto& f : t.flags) body += "<li>" + Escape(f) + "</li>";
    body += "</ul>";
    for (const auto& ch : t.changes.back()) {
      if (!ch.drift && !ch.trend) continue;
      PointSeries value{"value", {}}, low{"- sigma", {}}, high{"+ sigma", {}};
      for (size_t i = 0; i < t.calibrations.size(); ++i)
        for (const auto& k : t.calibrations[i].coefficients)
          if (k.name == ch.name) {
            const double x = static_cast<double>(i + 1), s = k.sigma ? *k.sigma : 0.0;
            svg::Point p;
            p.x = x;
            p.y = k.value;
            p.tip = t.calibrations[i].calibrated_at + ": " + html::Number(k.value) + " ± " + html::Number(s);
            value.points.push_back(p);
            p.tip.clear();
            p.y = k.value - s;
            low.points.push_back(p);
            p.y = k.value + s;
            high.points.push_back(p);
          }
      body += Scatter("p-" + t.serial + "-" + ch.name, t.serial + ": " + ch.name, "calibration", ch.unit,
                      {value, low, high});
    }
  }
  return html::Page("incal history", body);
}

std::vector<OutputFile> HistoryOutputs(const std::vector<ToolHistory>& tools, const DriftOptions& o) {
  return {OutputFile("history.csv", HistoryCsv(tools)), OutputFile("history.json", HistoryJson(tools, o)),
          OutputFile("history.html", HistoryHtml(tools, o))};
}

}  // namespace incal
