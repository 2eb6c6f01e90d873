#include "history/history_outputs.h"

#include <cmath>
#include <cstdio>
#include <ctime>

#include "base/csv_text.h"
#include "base/json_writer.h"
#include "base/number_text.h"
#include "outputs/html_page.h"
#include "outputs/svg_plot.h"

namespace incal {

namespace {

using svg::Escape;
using svg::PointSeries;
using svg::Scatter;

std::string G(double v) { return FormatG(v, 17); }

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
      const std::string head = CsvText(t.serial) + "," + c.calibrated_at + "," + c.manifest_sha256 + "," + c.status + ",";
      auto ch = t.changes[i].begin();  // in coefficient order, skipping uncompared ones
      for (size_t k = 0; k < c.coefficients.size(); ++k) {
        const RecordedCoefficient& x = c.coefficients[k];
        s += head + CsvText(x.name) + "," + G(x.value) + "," + Optional(x.sigma) + "," + CsvText(x.unit) + ",";
        if (ch != t.changes[i].end() && ch->coefficient == k) {
          s += G(ch->change) + "," + Optional(ch->sigma) + "," + (std::isnan(ch->limit) ? "" : G(ch->limit)) + "," +
               (ch->drift ? "1" : "0") + "," + (ch->trend ? "1" : "0");
          ++ch;
        } else {
          s += ",,,,";
        }
        s += "\n";
      }
    }
  return s;
}

std::string FleetCsv(const std::vector<CoefficientSpread>& fleet) {
  std::string s = "model,coefficient,unit,month,n,mean,std,min,max\n";
  for (const auto& c : fleet)
    for (const auto& m : c.months)
      s += CsvText(c.model) + "," + CsvText(c.name) + "," + CsvText(c.unit) + "," + m.month + "," + std::to_string(m.n) +
           "," + G(m.mean) + "," + G(m.std) + "," + G(m.min) + "," + G(m.max) + "\n";
  return s;
}

std::string HistoryJson(const std::vector<ToolHistory>& tools, const std::vector<CoefficientSpread>& fleet,
                        const DriftOptions& o) {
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
        const RecordedCoefficient& k = t.Of(i, ch);
        j.BeginObject().Key("name").Value(k.name).Key("value").ExactValue(k.value).Key("change").ExactValue(ch.change);
        j.Key("sigma").Value(ch.sigma).Key("limit").Value(std::isnan(ch.limit) ? std::optional<double>() : ch.limit);
        j.Key("drift").Value(ch.drift).Key("trend").Value(ch.trend).EndObject();
      }
      j.EndArray().EndObject();
    }
    j.EndArray().EndObject();
  }
  j.EndArray().Key("fleet").BeginArray();
  for (const auto& c : fleet) {
    j.BeginObject().Key("model").Value(c.model).Key("name").Value(c.name).Key("unit").Value(c.unit);
    j.Key("months").BeginArray();
    for (const auto& m : c.months) {
      j.BeginObject().Key("month").Value(m.month).Key("n").Value(m.n).Key("mean").ExactValue(m.mean);
      j.Key("std").ExactValue(m.std).Key("min").ExactValue(m.min).Key("max").ExactValue(m.max).EndObject();
    }
    j.EndArray().EndObject();
  }
  j.EndArray().EndObject();
  return j.str() + "\n";
}

namespace {

double Days(const std::string& iso) {
  const std::optional<std::time_t> t = ParseUtc(iso);
  return t ? static_cast<double>(*t) / 86400.0 : NAN;
}

// Coefficient k of tool t against time: the value with its sigma band, the
// calibration whose change is flagged labelled.
void AppendToolPlot(std::string* body, const ToolHistory& t, size_t k) {
  const RecordedCoefficient& last = t.calibrations.back().coefficients[k];
  PointSeries value{"value", {}}, low{"- sigma", {}}, high{"+ sigma", {}};
  for (size_t i = 0; i < t.calibrations.size(); ++i) {
    const CalibrationRecord& c = t.calibrations[i];
    const RecordedCoefficient* x = FindCoefficient(c, last.name, k);
    if (!x) continue;
    const double s = x->sigma ? *x->sigma : 0.0;
    svg::Point p;
    p.x = Days(c.calibrated_at);
    p.y = x->value;
    p.tip = c.calibrated_at + ": " + html::Number(x->value) + " ± " + html::Number(s) + " " + x->unit;
    for (const auto& ch : t.changes[i])
      if (ch.coefficient == static_cast<size_t>(x - c.coefficients.data()) && (ch.drift || ch.trend))
        p.label = ch.drift ? "drift" : "trend";
    value.points.push_back(p);
    p.tip.clear();
    p.label.clear();
    p.y = x->value - s;
    low.points.push_back(p);
    p.y = x->value + s;
    high.points.push_back(p);
  }
  svg::AppendScatter(body, "p-" + t.serial + "-" + last.name, t.serial + ": " + last.name, "calibrated", last.unit,
                     {value, low, high}, 0, svg::ScatterX::kDays);
}

void AppendFleetPlot(std::string* body, const CoefficientSpread& c) {
  PointSeries mean{"mean", {}}, lo{"mean - std", {}}, hi{"mean + std", {}}, least{"least", {}}, most{"largest", {}};
  for (const auto& m : c.months) {
    svg::Point p;
    p.x = Days(m.month + "-15");
    p.y = m.mean;
    p.tip = m.month + ": " + std::to_string(m.n) + " calibrations, mean " + html::Number(m.mean) + ", std " +
            html::Number(m.std) + " " + c.unit;
    mean.points.push_back(p);
    p.tip.clear();
    p.y = m.mean - m.std;
    lo.points.push_back(p);
    p.y = m.mean + m.std;
    hi.points.push_back(p);
    p.y = m.min;
    least.points.push_back(p);
    p.y = m.max;
    most.points.push_back(p);
  }
  svg::AppendScatter(body, "fleet-" + c.model + "-" + c.name, c.model + " " + c.name + ": the fleet by month",
                     "month", c.unit, {mean, lo, hi, least, most}, 0, svg::ScatterX::kDays);
}

}  // namespace

std::string HistoryHtml(const std::vector<ToolHistory>& tools, const std::vector<CoefficientSpread>& fleet,
                        const DriftOptions& o) {
  std::vector<std::vector<std::string>> rows;
  for (const auto& t : tools)
    rows.push_back({Escape(t.serial), std::to_string(t.calibrations.size()), Escape(t.calibrations.back().calibrated_at),
                    t.overdue ? "overdue" : "", std::to_string(t.flags.size())});
  const bool every = tools.size() <= kToolsPlottedInFull;
  std::string body = "<h1>Calibration history</h1><p>" + std::to_string(tools.size()) + " tools, " +
                     std::to_string(Flagged(tools)) + " with drift flags (a change beyond " + html::Number(o.k_sigma) +
                     " combined sigmas and beyond its physical limit). " +
                     (every ? "Every coefficient of each tool is plotted against time."
                            : "The flagged coefficients of the flagged tools are plotted against time (every "
                              "coefficient of each tool when there are at most " +
                                  std::to_string(kToolsPlottedInFull) + " tools, e.g. with --serial).") +
                     "</p>";
  body += html::Table("fleet", {"tool", "calibrations", "last", "overdue", "flags"}, rows);
  for (const auto& t : tools) {
    if (!every && !t.flagged()) continue;
    body += "<h2>" + Escape(t.serial) + "</h2><ul>";
    for (const auto& f : t.flags) body += "<li>" + Escape(f) + "</li>";
    body += "</ul>";
    const size_t last = t.calibrations.size() - 1;
    if (every) {
      for (size_t k = 0; k < t.calibrations[last].coefficients.size(); ++k) AppendToolPlot(&body, t, k);
    } else {
      for (const auto& ch : t.changes.back())
        if (ch.drift || ch.trend) AppendToolPlot(&body, t, ch.coefficient);
    }
  }
  body += "<h2>The fleet's spread of each coefficient by month</h2>";
  for (const auto& c : fleet) AppendFleetPlot(&body, c);
  return html::Page("incal history", body);
}

std::vector<OutputFile> HistoryOutputs(const std::vector<ToolHistory>& tools, const DriftOptions& o) {
  const std::vector<CoefficientSpread> fleet = FleetSpread(tools);
  return {OutputFile("history.csv", HistoryCsv(tools)), OutputFile("fleet.csv", FleetCsv(fleet)),
          OutputFile("history.json", HistoryJson(tools, fleet, o)), OutputFile("history.html", HistoryHtml(tools, fleet, o))};
}

const std::vector<std::string>& HistoryOutputNames() {
  static const std::vector<std::string> names = {"history.csv", "fleet.csv", "history.json", "history.html"};
  return names;
}

}  // namespace incal
