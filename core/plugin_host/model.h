// A model plugin instance seen from C++: owns the instance, caches the
// coefficient table, turns error codes into exceptions. (The solver
// counterpart is solver.h.)
#ifndef INCAL_MODEL_H_
#define INCAL_MODEL_H_

#include <string>
#include <vector>

#include "incal/plugin_abi.h"
#include "plugin_host/coefficient_types.h"
#include "plugin_host/plugin_options.h"
#include "plugin_host/plugin_registry.h"
#include "plugin_host/temperature_terms.h"

namespace incal {

class Model {
 public:
  // `path` is the config key of the options map, for messages ("model.options").
  Model(const LoadedPlugin& plugin, const OptionList& options, const std::string& path);
  ~Model();
  Model(const Model&) = delete;
  Model& operator=(const Model&) = delete;

  std::string name() const { return plugin_->name; }
  const OptionList& options() const { return options_; }
  bool UsesTriad(int triad) const { return (triads_ & INCAL_TRIAD_BIT(triad)) != 0; }
  uint32_t triads() const { return triads_; }
  // Evaluates only the triads in `present` (a dataset with one triad): the
  // others' coefficients are then not used.
  void RestrictTriads(uint32_t present) {
    triads_ &= present;
    for (int t = 0; t < INCAL_NUM_TRIADS; ++t)
      if (!UsesTriad(t)) columns_[t].clear();
  }
  size_t num_parameters() const { return names_.size(); }
  const std::vector<std::string>& parameter_names() const { return names_; }
  int group(size_t i) const { return groups_[i]; }
  int kind(size_t i) const { return kinds_[i]; }
  int axis(size_t i) const { return axes_[i]; }  // 0, 1, 2 or -1 (plugin_abi.h)
  const std::vector<size_t>& columns(int triad) const { return columns_[triad]; }

  const std::vector<std::string>& constant_names() const { return constant_names_; }
  std::vector<double> constants() const;
  void Prepare(const double* raw_g, const double* raw_b, size_t n);
  void SetConstants(const std::vector<double>& values);

  std::vector<double> Nominal(double scale_g, double scale_b) const;
  bool linear_in_parameters() const { return api_->linear_in_parameters && api_->linear_in_parameters(instance_); }
  // Whether the plugin states its correction in the normal form (ABI 2.1,
  // plugin_abi.h): a 2.0 plugin, or one without the entry, cannot.
  bool has_normal_form() const;
  // The normal form at one coefficient vector (num_parameters() values).
  // Throws Error naming the model when the plugin has none or fails.
  incal_normal_form NormalForm(const double* params) const;
  // Throws Error when the plugin reports a failure.
  void Evaluate(const incal_model_eval& request) const;

 private:
  // plugin_ and api_ live in the library, which the registry keeps open:
  // the registry outlives every Model made from it. instance_ is owned.
  const incal_plugin* plugin_;
  const incal_model_api* api_;
  void* instance_ = nullptr;
  OptionList options_;
  uint32_t triads_ = 0;
  std::vector<std::string> names_;
  std::vector<int> groups_, kinds_, axes_;
  std::vector<size_t> columns_[INCAL_NUM_TRIADS];
  std::vector<std::string> constant_names_;
};

// Per model coefficient: whether the triads the model evaluates use it (a
// coefficient of an absent triad, or the alignment between the triads when
// only one is present, is not).
std::vector<bool> UsedCoefficients(const Model& model);

// The rate triad's request (ABI 2.2) for n samples.
incal_model_eval RateEvalRequest(size_t n, const double* raw_w, double* out_w, double* jac_w = nullptr);

// A request for n stations: a triad's out and jac pointers are set only
// where its raw readings are given (a null raw: that triad is not
// evaluated). Coefficients are EvaluateBatch's, or set by the caller.
incal_model_eval EvalRequest(size_t n, const double* raw_g, const double* raw_b, double* out_g, double* out_b,
                             double* jac_g = nullptr, double* jac_b = nullptr);
// The same for one triad (INCAL_TRIAD_GRAVITY, _MAGNETIC or _RATE).
incal_model_eval TriadEvalRequest(int triad, size_t n, const double* raw, double* out, double* jac = nullptr);

// One batched evaluation of n = req.n stations (idx[i], or first + i when
// idx is null) with coefficients p: the one vector for all stations, or,
// with temperature terms, each station's coefficients at its temperature
// (gathered into *scratch). The caller sets req's raw, out and jac pointers.
void EvaluateBatch(const Model& model, const double* p, const TemperatureTerms* temperature, const size_t* idx,
                   size_t first, incal_model_eval req, std::vector<double>* scratch);


}  // namespace incal

#endif  // INCAL_MODEL_H_
