#include "outputs/station_columns.h"

#include <cmath>
#include <optional>

#include "outputs/fit_outputs.h"

namespace incal {

// Mirrors StationRows (fit_outputs.cc) cell for cell; a test compares the
// two on every column (tests/station_columns_test.cc).
StationColumns StationsAsColumns(const Dataset& d, const StationResults& r, const FitResult* fit) {
  StationColumns c;
  const size_t n = d.size();
  const bool ref = d.has_angles, grav = r.gravity, mag = d.has_magnetic, before = fit && ref;
  for (const std::string& name : StationsCsvColumns(d, fit != nullptr))
    if (name != "station" && name != "split") c.names.push_back(name);
  c.values.assign(c.names.size(), std::vector<double>(n, NAN));
  c.station = d.station;
  if (fit) {
    c.split.reserve(n);
    for (size_t s = 0; s < n; ++s) c.split.push_back(fit->prepared.is_holdout[s] ? "holdout" : "fit");
  }
  for (size_t s = 0; s < n; ++s) {
    size_t k = 0;
    auto put = [&](double v) { c.values[k++][s] = v; };
    auto opt = [&](const std::optional<double>& v) { put(v ? *v : NAN); };
    auto skip = [&](size_t count) { k += count; };
    auto normalised = [&](const std::vector<float>& v) { put(v.empty() ? NAN : static_cast<double>(v[s])); };
    if (ref) put(d.angles[s].inc_deg), put(d.angles[s].tf_deg), put(d.angles[s].azi_deg);
    for (int i = 0; i < 3; ++i) grav ? put(r.g[s][i]) : skip(1);
    for (int i = 0; i < 3; ++i) mag ? put(r.b[s][i]) : skip(1);
    if (!grav) {  // a magnetometer alone: its total only
      skip(ref ? 7 : 4);
      put(r.b[s].norm());
      skip(ref ? 2 : 1);
      if (before) skip(4), normalised(fit->evaluation.normalised_b);
      continue;
    }
    const ComputedAngles a = r.Angles(s);
    put(a.inc_deg), opt(a.tf_deg), opt(a.azi_deg);
    if (ref) put(r.errors[s].d_inc), opt(r.errors[s].d_tf), opt(r.errors[s].d_azi);
    put(a.g_total);
    mag ? put(a.b_total) : skip(1);
    opt(a.dip_deg);
    if (ref) put(r.errors[s].excluded ? 1 : 0);
    if (before) {
      const StationErrors& e = fit->evaluation.before_errors[s];
      put(e.d_inc), opt(e.d_tf), opt(e.d_azi);
      normalised(fit->evaluation.normalised_g);
      normalised(fit->evaluation.normalised_b);
    }
  }
  return c;
}

}  // namespace incal
