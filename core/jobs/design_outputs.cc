#include "jobs/design_outputs.h"

#include <cmath>
#include <cstdio>

#include "base/json_writer.h"
#include "base/number_text.h"
#include "incal/version.h"
#include "io/output_set.h"
#include "outputs/html_page.h"
#include "outputs/svg_plot.h"

namespace incal {
namespace {

std::string F(double v, int digits = 4) { return FormatG(v, digits); }

std::string TargetText(const DesignConfig& c) {
  switch (c.target.kind) {
    case DesignTargetKind::kWeakLimits: return "every sigma within the weak-coefficient limits (model.weak_limits)";
    case DesignTargetKind::kSigmas: return std::to_string(c.target.sigmas.size()) + " coefficient sigmas (target.sigmas)";
    case DesignTargetKind::kAzimuthRms:
      return "predicted validation AZIM RMS " + F(c.target.azimuth_rms_deg) + " deg (target.azimuth_rms_deg)";
  }
  return "";
}

std::string GapText(const Design& d, const TargetGap& g) {
  if (!std::isfinite(g.ratio)) return "undetermined";
  return F(g.ratio, 3) + (g.coefficient ? " (" + d.names[*g.coefficient] + ")" : std::string(" (AZIM)"));
}

std::string AnglesText(const AnglePrediction& a) {
  std::string s = "DEV " + F(a.dev_deg, 3) + " / " + F(a.dev_validation_deg, 3) + "  RB " + F(a.rb_deg, 3) + " / " +
                  F(a.rb_validation_deg, 3);
  if (a.has_azimuth) s += "  AZIM " + F(a.azim_deg, 3) + " / " + F(a.azim_validation_deg, 3);
  return s + " deg";
}

void WriteAngles(JsonWriter& j, const AnglePrediction& a) {
  j.BeginObject();
  j.Key("dev_deg").Value(a.dev_deg).Key("rb_deg").Value(a.rb_deg);
  if (a.has_azimuth) j.Key("azim_deg").Value(a.azim_deg);
  j.Key("dev_validation_deg").Value(a.dev_validation_deg).Key("rb_validation_deg").Value(a.rb_validation_deg);
  if (a.has_azimuth) j.Key("azim_validation_deg").Value(a.azim_validation_deg);
  j.EndObject();
}

void WriteGap(JsonWriter& j, const Design& d, const TargetGap& g) {
  j.Key("worst_ratio").Value(std::isfinite(g.ratio) ? std::optional<double>(g.ratio) : std::nullopt);
  j.Key("worst");
  if (g.coefficient)
    j.Value(d.names[*g.coefficient]);
  else
    j.Null();
  j.Key("meets_target").Value(g.Met());
}

svg::Point Pt(double x, double y, std::string tip) {
  svg::Point p;
  p.x = x, p.y = y, p.tip = std::move(tip);
  return p;
}

std::optional<double> Finite(double v) { return std::isfinite(v) ? std::optional<double>(v) : std::nullopt; }

}  // namespace

std::string ScheduleCsv(const Design& d, const DesignConfig& c) {
  std::string s = "# incal design: " + std::to_string(d.schedule.size()) + " positions for model " +
                  c.fit.model.plugin + ", " + std::to_string(c.repeat) + " reading(s) each, in run order\n";
  s += d.schedule_temp_c.empty() ? "station,inc,tf,azi\n" : "station,inc,tf,azi,temp\n";
  char id[32];
  for (size_t k = 0; k < d.schedule.size(); ++k) {
    std::snprintf(id, sizeof id, "P%03zu", k + 1);
    s += std::string(id) + "," + F(d.schedule[k].inc_deg, 10) + "," + F(d.schedule[k].tf_deg, 10) + "," +
         F(d.schedule[k].azi_deg, 10);
    if (!d.schedule_temp_c.empty()) s += "," + F(d.schedule_temp_c[k], 10);
    s += "\n";
  }
  return s;
}

namespace {

void WriteDesignJson(JsonWriter& j, const Design& d, const DesignConfig& c) {
  j.BeginObject();
  j.Key("incal_version").Value(INCAL_VERSION).Key("config").Value(c.config_path);
  j.Key("model").Value(c.fit.model.plugin);
  j.Key("target").BeginObject().Key("kind").Value(ToString(c.target.kind));
  if (c.target.kind == DesignTargetKind::kAzimuthRms) j.Key("azimuth_rms_deg").Value(c.target.azimuth_rms_deg);
  j.Key("min_redundancy").Value(c.target.min_redundancy).EndObject();
  j.Key("noise").BeginObject().Key("gravity").Value(c.noise_g).Key("magnetic").Value(c.noise_b).EndObject();
  j.Key("candidates").Value(d.candidates).Key("repeat").Value(c.repeat);
  j.Key("min_positions").Value(d.min_positions).Key("max_positions").Value(d.max_positions);
  j.Key("positions").Value(d.schedule.size()).Key("greedy_positions").Value(d.greedy_positions);
  j.Key("change_cost").Value(d.change_cost);
  WriteGap(j, d, d.gap);
  j.Key("schedule").BeginArray();
  for (size_t k = 0; k < d.schedule.size(); ++k) {
    j.BeginObject().Key("inc").Value(d.schedule[k].inc_deg).Key("tf").Value(d.schedule[k].tf_deg);
    j.Key("azi").Value(d.schedule[k].azi_deg);
    if (!d.schedule_temp_c.empty()) j.Key("temp").Value(d.schedule_temp_c[k]);
    j.EndObject();
  }
  j.EndArray();
  j.Key("coefficients").BeginArray();
  for (size_t i = 0; i < d.names.size(); ++i) {
    j.BeginObject().Key("name").Value(d.names[i]).Key("unit").Value(d.units[i]);
    j.Key("sigma").Value(d.prediction.sigma[static_cast<long>(i)]).Key("target").Value(Finite(d.target_sigma[i]));
    j.Key("ratio").Value(Finite(d.prediction.sigma[static_cast<long>(i)] / d.target_sigma[i]));
    if (d.compared && d.compared->prediction.determined)
      j.Key("compared_sigma").Value(d.compared->prediction.sigma[static_cast<long>(i)]);
    j.EndObject();
  }
  j.EndArray();
  j.Key("predicted");
  WriteAngles(j, d.prediction.angles);
  j.Key("curve").BeginArray();
  for (const DesignStep& s : d.curve) {
    j.BeginObject().Key("positions").Value(s.positions);
    WriteGap(j, d, s.gap);
    j.Key("sigma").BeginArray();  // per coefficient, in the order of `coefficients`
    for (Eigen::Index i = 0; i < s.prediction.sigma.size(); ++i) j.Value(s.prediction.sigma[i]);
    j.EndArray();
    j.Key("predicted");
    WriteAngles(j, s.prediction.angles);
    j.EndObject();
  }
  j.EndArray();
  if (d.compared) {
    const ComparedSchedule& k = *d.compared;
    j.Key("compared").BeginObject().Key("path").Value(k.path).Key("positions").Value(k.positions);
    j.Key("determined").Value(k.prediction.determined).Key("change_cost").Value(k.change_cost);
    if (k.prediction.determined) {
      WriteGap(j, d, k.gap);
      j.Key("predicted");
      WriteAngles(j, k.prediction.angles);
    }
    for (auto [key, n] : {std::pair{"designed_positions_same_worst", k.designed_for_worst},
                          std::pair{"designed_positions_every_sigma", k.designed_for_every}}) {
      j.Key(key);
      if (n)
        j.Value(*n);
      else
        j.Null();
    }
    j.EndObject();
  }
  j.Key("time_ms").Value(d.time_ms);
  j.EndObject();
}

}  // namespace

std::string DesignJson(const Design& d, const DesignConfig& c) {
  JsonWriter j;
  WriteDesignJson(j, d, c);
  return j.str() + "\n";
}

void DesignJson(const Design& d, const DesignConfig& c, JsonSink* sink) {
  JsonWriter j(sink);
  WriteDesignJson(j, d, c);
}

std::string DesignSummaryText(const Design& d, const DesignConfig& c) {
  std::string s = "incal design: model " + c.fit.model.plugin + ", target " + TargetText(c) + "\n";
  s += "candidates: " + std::to_string(d.candidates) + " positions, " + std::to_string(c.repeat) +
       " reading(s) each; noise " + F(c.noise_g) + " (gravity unit), " + F(c.noise_b) + " nT per axis\n";
  s += "designed: " + std::to_string(d.schedule.size()) + " positions (the greedy sequence met the target at " +
       std::to_string(d.greedy_positions) + "; at least " + std::to_string(d.min_positions) + " for " +
       F(c.target.min_redundancy, 3) + "x as many residuals as the " + std::to_string(d.names.size()) +
       " free coefficients)\n";
  s += "worst sigma/target " + GapText(d, d.gap) + "; change cost " + F(d.change_cost, 6) + " (per change: inclination " +
       F(c.cost.inclination) + ", toolface " + F(c.cost.toolface) + ", azimuth " + F(c.cost.azimuth) + ")\n";
  s += "predicted angle errors, calibration / validation (one reading's noise added), RMS over the candidates:\n  " +
       AnglesText(d.prediction.angles) + "\n\n";
  char line[160];
  s += d.schedule_temp_c.empty() ? "  #      inc      tf     azi\n" : "  #      inc      tf     azi    temp\n";
  for (size_t k = 0; k < d.schedule.size(); ++k) {
    std::snprintf(line, sizeof line, "%3zu %8.6g %7.6g %7.6g", k + 1, d.schedule[k].inc_deg, d.schedule[k].tf_deg,
                  d.schedule[k].azi_deg);
    s += line;
    if (!d.schedule_temp_c.empty()) std::snprintf(line, sizeof line, " %7.6g", d.schedule_temp_c[k]), s += line;
    s += "\n";
  }
  s += "\n  positions  worst sigma/target            AZIM calibration / validation deg\n";
  for (const DesignStep& st : d.curve) {
    if (!(st.positions <= 12 || st.positions % 5 == 0 || &st == &d.curve.back())) continue;
    std::snprintf(line, sizeof line, "  %9zu  %-28s  %s\n", st.positions, GapText(d, st.gap).c_str(),
                  st.prediction.angles.has_azimuth
                      ? (F(st.prediction.angles.azim_deg, 3) + " / " + F(st.prediction.angles.azim_validation_deg, 3)).c_str()
                      : "-");
    s += line;
  }
  if (d.compared) {
    const ComparedSchedule& k = *d.compared;
    s += "\ncompared: " + k.path + ": " + std::to_string(k.positions) + " positions, change cost " +
         F(k.change_cost, 6) + "\n";
    if (!k.prediction.determined) {
      s += "  it cannot determine every free coefficient\n";
    } else {
      s += "  worst sigma/target " + GapText(d, k.gap) + "; " + AnglesText(k.prediction.angles) + "\n";
      auto count = [&](const std::optional<size_t>& n) {
        return n ? std::to_string(*n) + " positions" : "more than " + std::to_string(d.max_positions) + " positions";
      };
      s += "  a designed schedule reaches its worst sigma/target with " + count(k.designed_for_worst) +
           ", and every one of its sigmas with " + count(k.designed_for_every) + "\n";
    }
  }
  return s;
}

std::string DesignHtml(const Design& d, const DesignConfig& c) {
  std::string body = "<h1>Stand design: " + svg::Escape(c.fit.model.plugin) + "</h1><p>" +
                     svg::Escape(TargetText(c)) + ". " + std::to_string(d.schedule.size()) + " positions chosen from " +
                     std::to_string(d.candidates) + " candidates by greedy addition and exchange on the predicted "
                     "sigmas (docs/design.md); worst sigma/target " + svg::Escape(GapText(d, d.gap)) + ".</p>";
  std::vector<std::vector<std::string>> rows;
  const bool temps = !d.schedule_temp_c.empty();
  for (size_t k = 0; k < d.schedule.size(); ++k) {
    rows.push_back({std::to_string(k + 1), html::Number(d.schedule[k].inc_deg), html::Number(d.schedule[k].tf_deg),
                    html::Number(d.schedule[k].azi_deg)});
    if (temps) rows.back().push_back(html::Number(d.schedule_temp_c[k]));
  }
  std::vector<std::string> header{"#", "inc", "tf", "azi"};
  if (temps) header.push_back("temp");
  body += "<h2>Schedule, in run order</h2>" + html::Table("schedule", header, rows);

  svg::PointSeries worst{"worst sigma / target (greedy sequence)", {}}, designed{"designed", {}}, compared{"compared", {}};
  svg::PointSeries dev{"DEV", {}}, rb{"RB", {}}, azim{"AZIM", {}}, azim_v{"AZIM validation", {}};
  for (const DesignStep& s : d.curve) {
    const double x = static_cast<double>(s.positions);
    worst.points.push_back(Pt(x, s.gap.ratio, std::to_string(s.positions) + " positions: " + GapText(d, s.gap)));
    const AnglePrediction& a = s.prediction.angles;
    dev.points.push_back(Pt(x, a.dev_deg, std::to_string(s.positions) + ": DEV " + F(a.dev_deg, 3) + " deg"));
    rb.points.push_back(Pt(x, a.rb_deg, std::to_string(s.positions) + ": RB " + F(a.rb_deg, 3) + " deg"));
    if (a.has_azimuth) {
      azim.points.push_back(Pt(x, a.azim_deg, std::to_string(s.positions) + ": AZIM " + F(a.azim_deg, 3) + " deg"));
      azim_v.points.push_back(Pt(x, a.azim_validation_deg, std::to_string(s.positions) + ": AZIM validation " +
                                                             F(a.azim_validation_deg, 3) + " deg"));
    }
  }
  designed.points.push_back(Pt(static_cast<double>(d.schedule.size()), d.gap.ratio, "designed: " + GapText(d, d.gap)));
  std::vector<svg::PointSeries> ratio_series{worst, designed};
  if (d.compared && d.compared->prediction.determined) {
    compared.points.push_back(Pt(static_cast<double>(d.compared->positions), d.compared->gap.ratio,
                               d.compared->path + ": " + GapText(d, d.compared->gap)));
    ratio_series.push_back(compared);
  }
  body += "<h2>How the prediction falls as positions are added</h2>";
  body += svg::Scatter("curve-ratio", "Worst sigma / target against positions (target met at or below 1)",
                       "positions", "sigma / target", ratio_series, 1.0);
  // Each coefficient's own curve: which ones more positions still improve.
  std::vector<svg::PointSeries> each;
  for (size_t i = 0; i < d.names.size(); ++i) {
    if (!std::isfinite(d.target_sigma[i])) continue;
    svg::PointSeries one{d.names[i], {}};
    for (const DesignStep& s : d.curve) {
      const double r = s.prediction.sigma[static_cast<long>(i)] / d.target_sigma[i];
      one.points.push_back(Pt(static_cast<double>(s.positions), r,
                              d.names[i] + ", " + std::to_string(s.positions) + " positions: " + F(r, 3)));
    }
    each.push_back(std::move(one));
  }
  if (!each.empty())
    body += svg::Scatter("curve-each", "sigma / target of each coefficient against positions", "positions",
                         "sigma / target", each, 1.0);
  std::vector<svg::PointSeries> angle_series{dev, rb};
  if (!azim.points.empty()) angle_series.push_back(azim), angle_series.push_back(azim_v);
  body += svg::Scatter("curve-angles", "Predicted angle errors (RMS over the candidates) against positions",
                       "positions", "deg", angle_series);

  std::vector<svg::Bar> bars;
  rows.clear();
  for (size_t i = 0; i < d.names.size(); ++i) {
    const double sigma = d.prediction.sigma[static_cast<long>(i)], ratio = sigma / d.target_sigma[i];
    if (std::isfinite(ratio)) bars.push_back({d.names[i], ratio, ratio, ratio, d.names[i] + ": " + F(ratio, 3)});
    rows.push_back({svg::Escape(d.names[i]), svg::Escape(d.units[i]), html::Number(sigma),
                    std::isfinite(d.target_sigma[i]) ? html::Number(d.target_sigma[i]) : "",
                    std::isfinite(ratio) ? html::Number(ratio, "%.3g") : "",
                    d.compared && d.compared->prediction.determined
                        ? html::Number(d.compared->prediction.sigma[static_cast<long>(i)])
                        : ""});
  }
  body += "<h2>Predicted sigma of every coefficient</h2>";
  if (!bars.empty()) body += svg::Bars("sigma-ratio", "sigma / target, designed schedule", "sigma / target", bars);
  body += html::Table("coefficients", {"coefficient", "unit", "sigma", "target", "sigma/target", "compared sigma"}, rows);
  body += "<pre>" + svg::Escape(DesignSummaryText(d, c)) + "</pre>";
  return html::Page("incal design", body);
}

const std::vector<std::string>& DesignOutputNames() {
  static const std::vector<std::string> names{"schedule.csv", "design.json", "design.html"};
  return names;
}

void WriteDesignOutputs(const Design& d, const DesignConfig& c, const std::string& dir) {
  WriteOutputSet(dir, {{"schedule.csv", ScheduleCsv(d, c)}, {"design.json", DesignJson(d, c)},
                       {"design.html", DesignHtml(d, c)}},
                 DesignOutputNames());
}

}  // namespace incal
