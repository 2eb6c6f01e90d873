#include "plugin_host/normal_form.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "base/errors.h"

namespace incal {

namespace {

// Visits every value of a normal form (the order NormalFormValues states).
template <class NF, class F>
void ForEachValue(NF& nf, F f) {
  for (auto& t : nf.triad) {
    for (uint32_t k = 0; k <= std::min<uint32_t>(t.power, INCAL_NORMAL_FORM_MAX_POWER); ++k)
      for (auto& c : t.poly[k]) f(c);
    for (auto& m : t.matrix) f(m);
    for (auto& b : t.bias) f(b);
  }
  for (auto& a : nf.alignment) f(a);
}

void CheckShape(const incal_normal_form& nf, const Model& model) {
  for (int t = 0; t < 2; ++t)
    if (model.UsesTriad(t) && (nf.triad[t].power < 1 || nf.triad[t].power > INCAL_NORMAL_FORM_MAX_POWER))
      throw Error(kExitInternal, "model '" + model.name() + "' states a normal form of power " +
                                     std::to_string(nf.triad[t].power) + "; expected 1 to " +
                                     std::to_string(INCAL_NORMAL_FORM_MAX_POWER));
  if (nf.alignment_form > INCAL_ALIGNMENT_EXACT)
    throw Error(kExitInternal, "model '" + model.name() + "' states an unknown alignment form " +
                                   std::to_string(nf.alignment_form));
}

// a - b, value by value (shape: a's).
incal_normal_form Difference(incal_normal_form a, const incal_normal_form& b) {
  std::vector<double> bv = NormalFormValues(b);
  size_t i = 0;
  ForEachValue(a, [&](double& v) { v -= bv[i++]; });
  return a;
}

bool SameShape(const incal_normal_form& a, const incal_normal_form& b) {
  return a.triad[0].power == b.triad[0].power && a.triad[1].power == b.triad[1].power &&
         a.alignment_form == b.alignment_form;
}

// N(p(T)) against the stated polynomial at a temperature away from T0.
void CheckAffine(const Model& model, const std::vector<double>& params, const TemperatureSpec& spec,
                 const NormalFormTerms& terms) {
  const size_t P = model.num_parameters();
  for (double dT : {37.0, -23.0}) {
    std::vector<double> temps = {spec.reference_c + dT}, at(P);
    TemperatureTerms tt(spec, temps, P);
    tt.StationParams(params.data(), 0, at.data());
    const std::vector<double> want = NormalFormValues(model.NormalForm(at.data()));
    const std::vector<double> got = NormalFormValues(NormalFormAt(terms, spec.reference_c + dT));
    double scale = 0;
    for (double w : want) scale = std::max(scale, std::abs(w));
    for (size_t i = 0; i < want.size(); ++i)
      if (!(std::abs(want[i] - got[i]) <= 1e-12 * scale + 1e-300))
        throw ConfigError("model '" + model.name() +
                          "': its normal form is not affine in its coefficients, so its temperature terms cannot "
                          "be stated as polynomials in temperature; it cannot be exported with temperature terms");
  }
}

}  // namespace

std::vector<double> NormalFormValues(const incal_normal_form& nf) {
  std::vector<double> v;
  ForEachValue(nf, [&](const double& x) { v.push_back(x); });
  return v;
}

NormalFormTerms StateNormalForm(const Model& model, const std::vector<double>& params, const TemperatureSpec& t) {
  const size_t P = model.num_parameters();
  if (params.size() != P * (t.order + 1))
    throw Error(kExitInternal, "StateNormalForm: " + std::to_string(params.size()) + " coefficients for model '" +
                                   model.name() + "' (" + std::to_string(P) + " per block)");
  NormalFormTerms out;
  out.reference_c = t.reference_c;
  out.triads = model.triads();
  out.by_power.push_back(model.NormalForm(params.data()));
  CheckShape(out.by_power[0], model);
  if (t.order == 0) return out;
  const std::vector<double> zero(P, 0.0);
  const incal_normal_form at_zero = model.NormalForm(zero.data());
  for (int k = 1; k <= t.order; ++k) {
    const incal_normal_form nk = model.NormalForm(params.data() + k * P);
    if (!SameShape(nk, out.by_power[0]) || !SameShape(at_zero, out.by_power[0]))
      throw ConfigError("model '" + model.name() + "': its normal form changes shape with its coefficients, so its "
                        "temperature terms cannot be stated; it cannot be exported with temperature terms");
    out.by_power.push_back(Difference(nk, at_zero));
  }
  CheckAffine(model, params, t, out);
  return out;
}

incal_normal_form NormalFormAt(const NormalFormTerms& terms, double temperature_c) {
  incal_normal_form nf = terms.by_power[0];
  const double d = temperature_c - terms.reference_c;
  double power = 1.0;
  for (size_t k = 1; k < terms.by_power.size(); ++k) {
    power *= d;
    const std::vector<double> add = NormalFormValues(terms.by_power[k]);
    size_t i = 0;
    ForEachValue(nf, [&](double& v) { v += add[i++] * power; });
  }
  return nf;
}

}  // namespace incal
