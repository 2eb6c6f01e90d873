#include "jobs/compare_outputs.h"

#include <cstdio>

#include "base/csv_text.h"
#include "base/json_writer.h"
#include "base/text_join.h"
#include "incal/version.h"
#include "io/output_set.h"
#include "jobs/compare_report_html.h"

namespace incal {
namespace {

// As report.json writes numbers, so the two compare exactly.
std::string Num(std::optional<double> v) {
  if (!v) return "";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.12g", *v);
  return buf;
}
std::optional<double> Rms(const SummaryStats& s) { return s.n ? std::optional<double>(s.rms) : std::nullopt; }
std::optional<double> Max(const SummaryStats& s) { return s.n ? std::optional<double>(s.max_abs) : std::nullopt; }
std::optional<double> Mean(const SummaryStats& s) { return s.n ? std::optional<double>(s.mean) : std::nullopt; }
std::optional<double> Std(const SummaryStats& s) { return s.n > 1 ? std::optional<double>(s.std) : std::nullopt; }

std::string WarningText(const ComparisonRow& r) {
  std::vector<std::string> t;
  for (const auto& w : r.warnings) t.push_back(w.text);
  return Join(t, "; ");
}

// The significance columns of a summary row (empty for a fold's row or an
// unassessed variant).
std::vector<std::string> SignificanceCells(const VariantSignificance* g) {
  std::vector<std::string> cells;
  for (const Difference* d : {&g->inc, &g->tf, &g->azi, &g->criterion})
    for (const std::optional<double>* x : {&d->value, &d->lo, &d->hi}) cells.push_back(Num(*x));
  cells.push_back(g->same_as_best ? "1" : "0");
  cells.push_back(g->recommended ? "1" : "0");
  return cells;
}
constexpr size_t kSignificanceColumns = 14;

// The row's columns in ComparisonColumns() order.
std::vector<std::string> Cells(const ComparisonRow& r, const VariantSignificance* g) {
  std::vector<std::string> sig = g ? SignificanceCells(g) : std::vector<std::string>(kSignificanceColumns);
  const AngleErrorStats& v = r.val;
  auto val = [&](std::optional<double> x) { return r.has_val ? Num(x) : std::string(); };
  return {CsvText(r.variant), CsvText(r.dataset), CsvText(r.fold), ToString(r.status), Num(r.coefficients), Num(r.iterations),
          Num(r.time_ms), Num(r.cost), Num(r.aic), Num(r.bic), Num(Rms(r.fit.inc)), Num(Rms(r.fit.tf)),
          Num(Rms(r.fit.azi)), val(Rms(v.inc)), val(Rms(v.tf)), val(Rms(v.azi)), val(Max(v.inc)), val(Max(v.tf)),
          val(Max(v.azi)), CsvText(Join(r.weak, ";")), CsvText(WarningText(r)), std::to_string(r.n_fit),
          std::to_string(r.n_val), Num(r.res_rms_g), Num(r.res_rms_b), val(Mean(v.inc)), val(Std(v.inc)),
          val(Mean(v.tf)), val(Std(v.tf)), val(Mean(v.azi)), val(Std(v.azi)),
          r.has_val ? std::to_string(v.tf.excluded) : "", Num(r.qc_pass_rate), sig[0], sig[1], sig[2], sig[3],
          sig[4], sig[5], sig[6], sig[7], sig[8], sig[9], sig[10], sig[11], sig[12], sig[13], CsvText(r.message)};
}

void WriteStatsJson(JsonWriter& j, const SummaryStats& s) {
  j.BeginObject().Key("n").Value(s.n).Key("excluded").Value(s.excluded);
  if (s.n)
    j.Key("mean").Value(s.mean).Key("std").Value(s.std).Key("rms").Value(s.rms).Key("max_abs").Value(s.max_abs);
  else
    j.Key("mean").Null().Key("std").Null().Key("rms").Null().Key("max_abs").Null();
  j.EndObject();
}

void WriteRowJson(JsonWriter& j, const ComparisonRow& r) {
  j.BeginObject();
  j.Key("variant").Value(r.variant).Key("dataset").Value(r.dataset).Key("fold").Value(r.fold);
  j.Key("status").Value(ToString(r.status)).Key("message").Value(r.message);
  j.Key("coefficients").Value(r.coefficients).Key("iterations").Value(r.iterations).Key("time_ms").Value(r.time_ms);
  j.Key("cost").Value(r.cost).Key("aic").Value(r.aic).Key("bic").Value(r.bic);
  j.Key("n_fit").Value(r.n_fit).Key("n_val").Value(r.n_val);
  j.Key("res_rms_g").Value(r.res_rms_g).Key("res_rms_b").Value(r.res_rms_b);
  for (int k = 0; k < 2; ++k) {
    if (k == 1 && !r.has_val) {
      j.Key("val").Null();
      continue;
    }
    const AngleErrorStats& a = k ? r.val : r.fit;
    j.Key(k ? "val" : "fit").BeginObject();
    j.Key("inc");
    WriteStatsJson(j, a.inc);
    j.Key("tf");
    WriteStatsJson(j, a.tf);
    j.Key("azi");
    WriteStatsJson(j, a.azi);
    j.EndObject();
  }
  j.Key("qc_pass_rate").Value(r.qc_pass_rate);
  j.Key("weak").BeginArray();
  for (const auto& w : r.weak) j.Value(w);
  j.EndArray();
  j.Key("warnings").BeginArray();
  for (const auto& w : r.warnings)
    j.BeginObject().Key("kind").Value(w.kind).Key("folds").Value(w.folds).Key("text").Value(w.text).EndObject();
  j.EndArray();
  j.EndObject();
}

std::string MdCell(const std::string& s) {
  std::string out;
  for (char c : s) out += c == '|' ? std::string("\\|") : c == '\n' ? std::string(" ") : std::string(1, c);
  return out;
}
std::string Fixed(std::optional<double> v, const char* fmt = "%.4f") {
  if (!v) return "";
  char buf[40];
  std::snprintf(buf, sizeof buf, fmt, *v);
  return buf;
}

// "+0.0001 [-0.0012, +0.0014]": a difference from the best and its interval.
std::string DifferenceText(const std::optional<VariantSignificance>& g) {
  if (!g || !g->criterion.value) return "";
  const Difference& d = g->criterion;
  if (!d.lo || !d.hi) return Fixed(d.value, "%+.4f");
  return Fixed(d.value, "%+.4f") + " [" + Fixed(d.lo, "%+.4f") + ", " + Fixed(d.hi, "%+.4f") + "]";
}
std::string SameText(const std::optional<VariantSignificance>& g) {
  if (!g) return "";
  return std::string(g->same_as_best ? "same" : "worse") + (g->recommended ? ", recommended" : "");
}
// The dataset's significance in a sentence.
std::string SignificanceLine(const Comparison& c, size_t d) {
  const DatasetSignificance& g = c.significance[d];
  if (!g.assessed) return "significance: not assessed: " + g.why_not;
  char level[16];
  std::snprintf(level, sizeof level, "%g%%", 100 * c.config->significance.level);
  return "recommended: " + g.reason + ". Differences from the best: " + ToString(g.criterion) + ", " + level +
         " paired bootstrap over " + std::to_string(g.units) + " " + g.unit + "s (" +
         std::to_string(c.config->significance.resamples) + " resamples, seed " +
         std::to_string(c.config->significance.seed) + ")";
}

}  // namespace

const std::vector<std::string>& ComparisonColumns() {
  static const std::vector<std::string> k = {
      "variant",     "dataset",     "fold",        "status",      "coefficients", "iterations",  "time_ms",
      "cost",        "aic",         "bic",         "fit_rms_inc", "fit_rms_tf",   "fit_rms_azi", "val_rms_inc",
      "val_rms_tf",  "val_rms_azi", "val_max_inc", "val_max_tf",  "val_max_azi",  "weak",        "warnings",
      "n_fit",       "n_val",       "res_rms_g",   "res_rms_b",   "val_mean_inc", "val_std_inc", "val_mean_tf",
      "val_std_tf",  "val_mean_azi", "val_std_azi", "val_excluded", "qc_pass_rate",
      "d_val_rms_inc", "d_val_rms_inc_lo", "d_val_rms_inc_hi", "d_val_rms_tf", "d_val_rms_tf_lo", "d_val_rms_tf_hi",
      "d_val_rms_azi", "d_val_rms_azi_lo", "d_val_rms_azi_hi", "d_criterion", "d_criterion_lo", "d_criterion_hi",
      "same_as_best", "recommended", "message"};
  return k;
}

std::string ComparisonCsv(const Comparison& c) {
  std::string out = Join(ComparisonColumns(), ",") + "\n";
  for (const auto& o : c.outcomes) {
    std::vector<const ComparisonRow*> rows;
    for (const auto& f : o.folds) rows.push_back(&f);
    if (o.folds.size() != 1 || o.folds.front().fold != "all") rows.push_back(&o.summary);
    for (const ComparisonRow* r : rows)
      out += Join(Cells(*r, r == &o.summary && o.significance ? &*o.significance : nullptr), ",") + "\n";
  }
  return out;
}

namespace {
void WriteComparisonJson(JsonWriter& j, const Comparison& c) {
  const CompareConfig& cfg = *c.config;
  j.BeginObject();
  j.Key("incal_version").Value(INCAL_VERSION).Key("config").Value(cfg.path).Key("base").Value(cfg.base_path);
  j.Key("validation").BeginObject().Key("kind").Value(ToString(cfg.validation.kind));
  if (cfg.validation.kind == ValidationKind::kKFold) j.Key("k").Value(cfg.validation.k).Key("seed").Value(static_cast<long>(cfg.validation.seed));
  if (cfg.validation.kind == ValidationKind::kLeaveToolfaceSectorOut) j.Key("sector_deg").Value(cfg.validation.sector_deg);
  if (cfg.validation.kind == ValidationKind::kLeaveOneInclinationOut) j.Key("tolerance_deg").Value(cfg.validation.tolerance_deg);
  if (cfg.validation.kind == ValidationKind::kLeaveGroupOut) j.Key("column").Value(cfg.validation.column);
  j.EndObject();
  j.Key("rank_by").Value(ToString(cfg.rank_by)).Key("time_ms").Value(c.time_ms);
  j.Key("significance").BeginObject().Key("resamples").Value(cfg.significance.resamples);
  j.Key("seed").Value(static_cast<long>(cfg.significance.seed)).Key("level").Value(cfg.significance.level);
  j.Key("negligible_deg").Value(cfg.significance.negligible_deg).Key("time_ms").Value(c.significance_ms).EndObject();
  j.Key("datasets").BeginArray();
  for (size_t d = 0; d < c.datasets.size(); ++d) {
    j.BeginObject().Key("path").Value(c.datasets[d]->path).Key("stations").Value(c.datasets[d]->size());
    const DatasetSignificance& g = c.significance[d];
    j.Key("significance").BeginObject().Key("assessed").Value(g.assessed);
    if (g.assessed) {
      j.Key("criterion").Value(ToString(g.criterion)).Key("unit").Value(g.unit).Key("units").Value(g.units);
      j.Key("best").Value(cfg.variants[c.outcomes[g.best].variant].name);
      j.Key("recommended").Value(cfg.variants[c.outcomes[*g.recommended].variant].name).Key("reason").Value(g.reason);
    } else {
      j.Key("why_not").Value(g.why_not);
    }
    j.EndObject();
    j.Key("folds").BeginArray();
    for (const auto& f : c.folds[d]) {
      j.BeginObject().Key("name").Value(f.name).Key("validation_stations").BeginArray();
      for (size_t s = 0; s < f.validation.size(); ++s)
        if (f.validation[s]) j.Value(c.datasets[d]->station[s]);
      j.EndArray().EndObject();
    }
    j.EndArray().EndObject();
  }
  j.EndArray();
  j.Key("variants").BeginArray();
  for (size_t d = 0; d < c.ranking.size(); ++d)
    for (size_t rank = 0; rank < c.ranking[d].size(); ++rank) {
      const VariantOutcome& o = c.outcomes[c.ranking[d][rank]];
      const CompareVariant& v = cfg.variants[o.variant];
      j.BeginObject().Key("name").Value(v.name).Key("settings").Value(v.settings).Key("dataset").Value(o.summary.dataset);
      j.Key("ranked").Value(o.ranked);
      if (o.ranked) j.Key("rank").Value(rank + 1); else j.Key("rank").Null();
      j.Key("not_ranked_reason").Value(o.not_ranked_reason);
      j.Key("significance");
      if (o.significance) {
        const VariantSignificance& g = *o.significance;
        j.BeginObject();
        const char* names[] = {"val_rms_inc", "val_rms_tf", "val_rms_azi", "criterion"};
        const Difference* diffs[] = {&g.inc, &g.tf, &g.azi, &g.criterion};
        for (int k = 0; k < 4; ++k)
          j.Key(names[k]).BeginObject().Key("difference").Value(diffs[k]->value).Key("lo").Value(diffs[k]->lo)
              .Key("hi").Value(diffs[k]->hi).EndObject();
        j.Key("same_as_best").Value(g.same_as_best).Key("recommended").Value(g.recommended).EndObject();
      } else {
        j.Null();
      }
      j.Key("summary");
      WriteRowJson(j, o.summary);
      j.Key("folds").BeginArray();
      for (const auto& f : o.folds) WriteRowJson(j, f);
      j.EndArray();
      j.Key("coefficients").BeginArray();
      if (o.representative)
        for (const auto& k : o.representative->coefficients)
          j.BeginObject().Key("name").Value(k.name).Key("value").Value(k.value).Key("sigma").Value(k.sigma)
              .Key("unit").Value(k.unit).Key("fixed").Value(k.fixed).Key("weak").Value(k.weak).EndObject();
      j.EndArray();
      j.EndObject();
    }
  j.EndArray();
  j.EndObject();
}
}  // namespace

std::string ComparisonJson(const Comparison& c) {
  JsonWriter j;
  WriteComparisonJson(j, c);
  return j.str();
}

void ComparisonJson(const Comparison& c, JsonSink* sink) {
  JsonWriter j(sink);
  WriteComparisonJson(j, c);
}

std::string ComparisonMarkdown(const Comparison& c) {
  const CompareConfig& cfg = *c.config;
  std::string s = "# incal comparison\n\nConfig `" + cfg.path + "`, base `" + cfg.base_path + "`; validation: " +
                  ToString(cfg.validation.kind) + ". Ranked by `" + ToString(cfg.rank_by) +
                  "` of the summary row (smaller is better); only variants whose every fit converged are ranked. "
                  "Angles in degrees.\n";
  for (size_t d = 0; d < c.ranking.size(); ++d) {
    s += "\n## " + MdCell(c.datasets[d]->path) + " (" + std::to_string(c.datasets[d]->size()) + " stations, " +
         std::to_string(c.folds[d].size()) + " fold" + (c.folds[d].size() == 1 ? "" : "s") + ")\n\n";
    s += "| rank | variant | coefficients | val DEV rms | val RB rms | val AZIM rms | val AZIM max | fit AZIM rms | BIC | "
         "Δ " + std::string(ToString(c.significance[d].criterion)) + " [interval] | same as best | "
         "warnings |\n|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---|---|\n";
    std::string unranked, warnings;
    for (size_t rank = 0; rank < c.ranking[d].size(); ++rank) {
      const VariantOutcome& o = c.outcomes[c.ranking[d][rank]];
      const ComparisonRow& r = o.summary;
      const std::string name = MdCell(cfg.variants[o.variant].name);
      auto v = [&](const SummaryStats& x, bool max) { return r.has_val ? Fixed(max ? Max(x) : Rms(x)) : std::string(); };
      s += "| " + (o.ranked ? std::to_string(rank + 1) : std::string("–")) + " | " + name + " | " + Fixed(r.coefficients, "%.0f") +
           " | " + v(r.val.inc, false) + " | " + v(r.val.tf, false) + " | " + v(r.val.azi, false) + " | " + v(r.val.azi, true) +
           " | " + Fixed(Rms(r.fit.azi)) + " | " + Fixed(r.bic, "%.1f") + " | " + DifferenceText(o.significance) +
           " | " + SameText(o.significance) + " | " +
           (r.warnings.empty() ? "" : std::to_string(r.warnings.size()) + " (see below)") + " |\n";
      if (!o.ranked) unranked += "- **" + name + "**: " + MdCell(o.not_ranked_reason) + "\n";
      for (const auto& w : r.warnings) warnings += "- **" + name + "**: " + MdCell(w.text) + "\n";
    }
    s += "\n" + MdCell(SignificanceLine(c, d)) + ".\n";
    if (!unranked.empty()) s += "\n### Not ranked\n\n" + unranked;
    if (!warnings.empty()) s += "\n### Warnings\n\n" + warnings;
  }
  return s;
}

std::string ComparisonSummaryText(const Comparison& c) {
  const CompareConfig& cfg = *c.config;
  std::string s;
  char buf[512];
  for (size_t d = 0; d < c.ranking.size(); ++d) {
    s += c.datasets[d]->path + " (validation " + ToString(cfg.validation.kind) + ", ranked by " + ToString(cfg.rank_by) + ")\n";
    std::snprintf(buf, sizeof buf, "  %4s  %-34s %5s %10s %10s %10s %10s  %-28s %-17s %s\n", "rank", "variant", "coefs",
                  "val DEV", "val RB", "val AZIM", "BIC", "vs best [interval]", "", "notes");
    s += buf;
    for (size_t rank = 0; rank < c.ranking[d].size(); ++rank) {
      const VariantOutcome& o = c.outcomes[c.ranking[d][rank]];
      const ComparisonRow& r = o.summary;
      auto v = [&](const SummaryStats& x) { return r.has_val ? Fixed(Rms(x)) : std::string("-"); };
      std::string notes = o.ranked ? "" : "not ranked: " + o.not_ranked_reason;
      if (!r.warnings.empty()) notes += (notes.empty() ? "" : "; ") + std::to_string(r.warnings.size()) + " warning(s)";
      if (notes.size() > 90) notes = notes.substr(0, 87) + "...";
      std::snprintf(buf, sizeof buf, "  %4s  %-34s %5s %10s %10s %10s %10s  %-28s %-17s %s\n",
                    o.ranked ? std::to_string(rank + 1).c_str() : "-", cfg.variants[o.variant].name.c_str(),
                    Fixed(r.coefficients, "%.0f").c_str(), v(r.val.inc).c_str(), v(r.val.tf).c_str(),
                    v(r.val.azi).c_str(), Fixed(r.bic, "%.1f").c_str(), DifferenceText(o.significance).c_str(),
                    SameText(o.significance).c_str(), notes.c_str());
      std::string line = buf;
      while (line.size() > 1 && line[line.size() - 2] == ' ') line.erase(line.size() - 2, 1);  // no trailing blanks
      s += line;
    }
    s += "  " + SignificanceLine(c, d) + "\n";
  }
  return s;
}

std::vector<std::string> ComparisonOutputNames() {
  return {"comparison.csv", "comparison.json", "comparison.md", "report.html"};
}

void WriteComparisonOutputs(const Comparison& c, const std::string& dir) {
  WriteOutputSet(dir,
                 {{"comparison.csv", ComparisonCsv(c)},
                  {"comparison.json", ComparisonJson(c)},
                  {"comparison.md", ComparisonMarkdown(c)},
                  {"report.html", ComparisonReportHtml(c)}},
                 ComparisonOutputNames());
}

}  // namespace incal
