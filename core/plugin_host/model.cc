#include "plugin_host/model.h"

#include <algorithm>

#include "base/errors.h"
#include "base/text_match.h"
#include "io/yaml_util.h"

namespace incal {

std::vector<bool> UsedCoefficients(const Model& model) {
  std::vector<bool> used(model.num_parameters(), false);
  const bool both = model.UsesTriad(INCAL_TRIAD_GRAVITY) && model.UsesTriad(INCAL_TRIAD_MAGNETIC);
  for (int t : {INCAL_TRIAD_GRAVITY, INCAL_TRIAD_MAGNETIC})
    for (size_t c : model.columns(t)) used[c] = both || model.group(c) != INCAL_GROUP_ALIGNMENT;
  for (size_t c : model.columns(INCAL_TRIAD_RATE)) used[c] = true;
  return used;
}

Model::Model(const LoadedPlugin& plugin, const OptionList& options, const std::string& path)
    : plugin_(plugin.plugin), api_(plugin.plugin->model), options_(RenameDeprecatedOptions(*plugin.plugin, options, path)) {
  CheckPluginOptionKeys(*plugin_, options_, path);
  std::vector<incal_option> c = ToCOptions(options_);
  char err[1024] = "";
  const auto serial = SerialLock(plugin_);
  instance_ = api_->create(c.data(), c.size(), err, sizeof err);
  if (instance_ == nullptr) throw ConfigError(path + "." + std::string(err));
  triads_ = api_->triads(instance_);
  // A plugin built before 2.2 knows no rate triad: its request has no rate fields.
  if (PluginAbiMinor(*plugin_) < 2) triads_ &= ~INCAL_TRIAD_BIT(INCAL_TRIAD_RATE);
  const size_t n = api_->num_parameters(instance_);
  for (size_t i = 0; i < n; ++i) {
    names_.emplace_back(api_->parameter_name(instance_, i));
    groups_.push_back(api_->parameter_group(instance_, i));
    kinds_.push_back(api_->parameter_kind(instance_, i));
    axes_.push_back(api_->parameter_axis(instance_, i));
  }
  for (int t : {INCAL_TRIAD_GRAVITY, INCAL_TRIAD_MAGNETIC, INCAL_TRIAD_RATE}) {
    if (!UsesTriad(t)) continue;
    const size_t* idx = nullptr;
    const size_t k = api_->triad_columns(instance_, t, &idx);
    columns_[t].assign(idx, idx + k);
  }
  for (size_t i = 0; i < api_->num_constants(instance_); ++i)
    constant_names_.emplace_back(api_->constant_name(instance_, i));
}

Model::~Model() {
  const auto serial = SerialLock(plugin_);
  if (instance_) api_->destroy(instance_);
}

std::vector<double> Model::constants() const {
  std::vector<double> v(constant_names_.size());
  if (!v.empty()) api_->get_constants(instance_, v.data());
  return v;
}

void Model::Prepare(const double* raw_g, const double* raw_b, size_t n) {
  char err[1024] = "";
  const auto serial = SerialLock(plugin_);
  if (api_->prepare(instance_, raw_g, raw_b, n, err, sizeof err) != 0)
    throw DataError("model '" + name() + "' cannot be prepared from this data: " + err);
}

void Model::SetConstants(const std::vector<double>& values) {
  if (values.size() != constant_names_.size())
    throw DataError("model '" + name() + "' expects " + std::to_string(constant_names_.size()) + " constants");
  char err[1024] = "";
  if (!values.empty() && api_->set_constants(instance_, values.data(), err, sizeof err) != 0)
    throw DataError("model '" + name() + "' refused its constants: " + err);
}

std::vector<double> Model::Nominal(double scale_g, double scale_b) const {
  std::vector<double> p(num_parameters());
  api_->nominal(instance_, scale_g, scale_b, p.data());
  return p;
}

void Model::Evaluate(const incal_model_eval& request) const {
  const auto serial = SerialLock(plugin_);
  char err[1024] = "";
  if (api_->evaluate(instance_, &request, err, sizeof err) != 0)
    throw Error(kExitNotConverged, "model '" + name() + "' failed to evaluate: " + err);
}

bool Model::has_normal_form() const { return PluginAbiMinor(*plugin_) >= 1 && api_->normal_form != nullptr; }

incal_normal_form Model::NormalForm(const double* params) const {
  if (!has_normal_form())
    throw ConfigError("model '" + name() + "' cannot state its correction in the normal form (" +
                      (PluginAbiMinor(*plugin_) < 1 ? "its plugin was built for plugin interface 2.0"
                                                    : "its plugin has no normal_form entry") +
                      "), so it cannot be exported");
  const auto serial = SerialLock(plugin_);
  char err[1024] = "";
  incal_normal_form out{};
  if (api_->normal_form(instance_, params, &out, err, sizeof err) != 0)
    throw Error(kExitInternal, "model '" + name() + "' failed to state its normal form: " + err);
  return out;
}

incal_model_eval EvalRequest(size_t n, const double* raw_g, const double* raw_b, double* out_g, double* out_b,
                             double* jac_g, double* jac_b) {
  incal_model_eval req{};
  req.n = n;
  req.raw_g = raw_g;
  req.raw_b = raw_b;
  req.out_g = raw_g ? out_g : nullptr;
  req.out_b = raw_b ? out_b : nullptr;
  req.jac_g = raw_g ? jac_g : nullptr;
  req.jac_b = raw_b ? jac_b : nullptr;
  return req;
}

incal_model_eval RateEvalRequest(size_t n, const double* raw_w, double* out_w, double* jac_w) {
  incal_model_eval req{};
  req.n = n;
  req.raw_w = raw_w;
  req.out_w = out_w;
  req.jac_w = jac_w;
  return req;
}

incal_model_eval TriadEvalRequest(int triad, size_t n, const double* raw, double* out, double* jac) {
  if (triad == INCAL_TRIAD_RATE) return RateEvalRequest(n, raw, out, jac);
  return triad == INCAL_TRIAD_GRAVITY ? EvalRequest(n, raw, nullptr, out, nullptr, jac, nullptr)
                                      : EvalRequest(n, nullptr, raw, nullptr, out, nullptr, jac);
}

void EvaluateBatch(const Model& model, const double* p, const TemperatureTerms* temperature, const size_t* idx,
                   size_t first, incal_model_eval req, std::vector<double>* scratch) {
  req.params = p;
  req.params_stride = 0;
  if (temperature) {
    const size_t P = model.num_parameters();
    if (scratch->size() < req.n * P) scratch->resize(req.n * P);
    StationCoefficients(temperature, p, P, idx, first, req.n, scratch->data());
    req.params = scratch->data();
    req.params_stride = P;
  }
  model.Evaluate(req);
}

}  // namespace incal
