#include "outputs/rate_series_outputs.h"

#include "base/number_text.h"

namespace incal {

std::string RateMotionsCsv(const RateSeriesResult& r) {
  std::string out = "motion,from_interval,to_interval,first_line,last_line,duration_s,turn_deg,residual_start_deg,"
                    "residual_deg\n";
  for (size_t k = 0; k < r.motions.size(); ++k) {
    const RateMotionReport& m = r.motions[k];
    out += "M" + std::to_string(k + 1) + ",I" + std::to_string(m.from_interval) + ",I" +
           std::to_string(m.from_interval + 1) + "," + std::to_string(m.first_line) + "," +
           std::to_string(m.last_line) + "," + FormatG(m.duration_s, 8) + "," + FormatG(m.turn_deg, 8) + "," +
           FormatG(m.residual_before_deg, 8) + "," + FormatG(m.residual_deg, 8) + "\n";
  }
  return out;
}

void WriteRateSeriesJson(JsonWriter& j, const RateSeriesResult& r) {
  j.Key("rate_series").BeginObject();
  j.Key("bias").Value(r.bias);
  if (r.bias == "initial_period") j.Key("bias_period_s").Value(r.bias_period_s).Key("bias_samples").Value(r.bias_samples);
  j.Key("start_scale").Value(r.start_scale).Key("iterations").Value(r.iterations);
  j.Key("solver_message").Value(r.solver_message);
  j.Key("cost_initial").Value(r.cost_initial).Key("cost_final").Value(r.cost_final);
  j.Key("residual_rms_start_deg").Value(r.rms_before_deg).Key("residual_rms_deg").Value(r.rms_deg);
  j.Key("rest_rms_deg_h").Value(r.rest_rms_deg_h).Key("noise").Value(r.noise).Key("seconds").Value(r.seconds);
  j.Key("motions").BeginArray();
  for (const RateMotionReport& m : r.motions) {
    j.BeginObject().Key("from_interval").Value(m.from_interval).Key("first_line").Value(m.first_line);
    j.Key("last_line").Value(m.last_line).Key("duration_s").Value(m.duration_s).Key("turn_deg").Value(m.turn_deg);
    j.Key("residual_start_deg").Value(m.residual_before_deg).Key("residual_deg").Value(m.residual_deg).EndObject();
  }
  j.EndArray();
  j.EndObject();
}

std::string RateSeriesSummaryLine(const RateSeriesResult& r) {
  std::string bias = r.bias == "fitted" ? "fitted"
                                        : "the mean of the first " + FormatG(r.bias_period_s, 4) + " s (" +
                                              std::to_string(r.bias_samples) + " samples)";
  return "rate triad: " + std::to_string(r.motions.size()) +
         " motions between still intervals, end-of-motion gravity-direction residual RMS " + FormatG(r.rms_deg, 4) +
         " deg (" + FormatG(r.rms_before_deg, 4) + " deg at the start scale " + FormatG(r.start_scale, 6) +
         "), bias " + bias + ", " + std::to_string(r.iterations) + " iterations; at rest |W| - Earth's rate RMS " +
         FormatG(r.rest_rms_deg_h, 3) + " deg/h over the intervals\n";
}

}  // namespace incal
