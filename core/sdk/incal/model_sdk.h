// Model plugin SDK: write a correction once as a templated functor, get a
// complete incal model plugin with exact Jacobians from ceres::Jet.
//
// Recipe (see plugins/models/linear21/ for a complete example):
//
//   class MyModel : public incal::sdk::ModelBase {
//    public:
//     explicit MyModel(const incal::sdk::Options& options);  // may throw OptionError
//     uint32_t Triads() const;                               // INCAL_TRIAD_BIT(...) set
//     const std::vector<incal::sdk::Coefficient>& Coefficients() const;
//     const std::vector<size_t>& Columns(int triad) const;  // ascending coefficient indices
//     void Nominal(double scale_g, double scale_b, double* params) const;
//     // out = corrected triad; cols[k] is coefficient Columns(triad)[k].
//     template <typename T>
//     void Correct(int triad, const T* cols, const double* raw, T* out) const;
//   };
//   INCAL_MODEL_PLUGIN(MyModel, "my-model", "what it is", kOptionNames, "help text")
//
// Optional, by hiding ModelBase's defaults: data-derived constants
// (ConstantNames / Prepare / Constants / SetConstants), a hand-written
// batch Jacobian (kHasAnalyticJacobian = true plus EvaluateAnalytic), and
// the normal form that makes the model exportable (kHasNormalForm = true
// plus `void NormalForm(const double* params, incal_normal_form* out) const`,
// plugin_abi.h; it may throw). When
// EvaluateAnalytic returns false the Jet path runs instead; a model offers an
// option (linear21: `jacobian: jet`) so tests can compare the two.
//
// Thread safety: Correct and EvaluateAnalytic must be const and keep no
// mutable state, so that one instance may be evaluated from many threads.
//
// Exceptions: the constructor, Prepare, SetConstants, Correct and
// EvaluateAnalytic may throw (anything: the glue catches every type and
// returns the message to the host). Triads, Coefficients, Columns, Nominal
// and Constants are reached through C entries with no error return and
// must not throw (a throw there calls std::terminate).
#ifndef INCAL_MODEL_SDK_H_
#define INCAL_MODEL_SDK_H_

#include <cstdint>
#include <exception>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <ceres/jet.h>

#include "incal/plugin_abi.h"
#include "incal/sdk_options.h"

namespace incal {
namespace sdk {

struct Coefficient {
  std::string name;
  incal_group group;
  incal_coefficient_kind kind;
  int axis = -1;  // 0, 1, 2 for the x, y, z sensor of its triad; -1: no single axis
};

// Largest number of coefficients one triad's output may depend on.
constexpr size_t kMaxTriadColumns = 64;

class ModelBase {
 public:
  static constexpr bool kHasAnalyticJacobian = false;
  static constexpr bool kLinearInParameters = false;
  static constexpr bool kHasNormalForm = false;
  std::vector<std::string> ConstantNames() const { return {}; }
  void Prepare(const double* /*raw_g*/, const double* /*raw_b*/, size_t /*n*/) {}
  std::vector<double> Constants() const { return {}; }
  void SetConstants(const double* /*values*/) {}
  bool EvaluateAnalytic(const incal_model_eval& /*request*/) const { return false; }
};

namespace internal {

template <class M>
struct Instance {
  explicit Instance(const Options& options) : model(options) {
    for (const auto& name : model.ConstantNames()) constant_names.push_back(name);
  }
  M model;
  std::vector<std::string> constant_names;
};

// Values only: plain doubles.
template <class M>
void CorrectTriadValues(const M& model, int triad, const incal_model_eval& r, const double* raw,
                        double* out) {
  const std::vector<size_t>& cols = model.Columns(triad);
  double p[kMaxTriadColumns];
  for (size_t s = 0; s < r.n; ++s) {
    const double* ps = r.params + s * r.params_stride;
    for (size_t k = 0; k < cols.size(); ++k) p[k] = ps[cols[k]];
    model.Correct(triad, p, raw + 3 * s, out + 3 * s);
  }
}

// Values and Jacobian with Jet<double, N>, N >= number of columns (spare
// lanes stay zero and are not copied out).
template <class M, int N>
void CorrectTriadJets(const M& model, int triad, const incal_model_eval& r, const double* raw,
                      double* out, double* jac) {
  using Jet = ceres::Jet<double, N>;
  const std::vector<size_t>& cols = model.Columns(triad);
  const size_t nc = cols.size();
  Jet p[kMaxTriadColumns];  // sized for any model: the compiler sees every dispatch branch
  Jet o[3];
  for (size_t s = 0; s < r.n; ++s) {
    const double* ps = r.params + s * r.params_stride;
    for (size_t k = 0; k < nc; ++k) p[k] = Jet(ps[cols[k]], static_cast<int>(k));
    model.Correct(triad, p, raw + 3 * s, o);
    for (int i = 0; i < 3; ++i) {
      if (out) out[3 * s + i] = o[i].a;
      double* row = jac + (3 * s + i) * nc;
      for (size_t k = 0; k < nc; ++k) row[k] = o[i].v[k];
    }
  }
}

template <class M>
void CorrectTriadJetsDispatch(const M& model, int triad, const incal_model_eval& r,
                              const double* raw, double* out, double* jac) {
  const size_t nc = model.Columns(triad).size();
  if (nc <= 4) return CorrectTriadJets<M, 4>(model, triad, r, raw, out, jac);
  if (nc <= 8) return CorrectTriadJets<M, 8>(model, triad, r, raw, out, jac);
  if (nc <= 12) return CorrectTriadJets<M, 12>(model, triad, r, raw, out, jac);
  if (nc <= 16) return CorrectTriadJets<M, 16>(model, triad, r, raw, out, jac);
  if (nc <= 24) return CorrectTriadJets<M, 24>(model, triad, r, raw, out, jac);
  if (nc <= 32) return CorrectTriadJets<M, 32>(model, triad, r, raw, out, jac);
  if (nc <= 48) return CorrectTriadJets<M, 48>(model, triad, r, raw, out, jac);
  return CorrectTriadJets<M, 64>(model, triad, r, raw, out, jac);
}

// A request's raw, out and jac pointers for one triad.
inline const double* TriadRaw(const incal_model_eval& r, int triad) {
  return triad == INCAL_TRIAD_GRAVITY ? r.raw_g : triad == INCAL_TRIAD_MAGNETIC ? r.raw_b : r.raw_w;
}
inline double* TriadOut(const incal_model_eval& r, int triad) {
  return triad == INCAL_TRIAD_GRAVITY ? r.out_g : triad == INCAL_TRIAD_MAGNETIC ? r.out_b : r.out_w;
}
inline double* TriadJac(const incal_model_eval& r, int triad) {
  return triad == INCAL_TRIAD_GRAVITY ? r.jac_g : triad == INCAL_TRIAD_MAGNETIC ? r.jac_b : r.jac_w;
}

template <class M>
void EvaluateWithJets(const M& model, const incal_model_eval& r) {
  const uint32_t triads = model.Triads();
  for (int triad : {INCAL_TRIAD_GRAVITY, INCAL_TRIAD_MAGNETIC, INCAL_TRIAD_RATE}) {
    if (!(triads & INCAL_TRIAD_BIT(triad))) continue;
    const double* raw = TriadRaw(r, triad);
    double* out = TriadOut(r, triad);
    double* jac = TriadJac(r, triad);
    if (raw == nullptr || (out == nullptr && jac == nullptr)) continue;
    if (jac == nullptr)
      CorrectTriadValues(model, triad, r, raw, out);
    else
      CorrectTriadJetsDispatch(model, triad, r, raw, out, jac);
  }
}

// Checks that a model's tables are consistent; returns an error or "".
template <class M>
std::string CheckTables(const M& model) {
  const size_t np = model.Coefficients().size();
  for (int triad : {INCAL_TRIAD_GRAVITY, INCAL_TRIAD_MAGNETIC, INCAL_TRIAD_RATE}) {
    if (!(model.Triads() & INCAL_TRIAD_BIT(triad))) continue;
    const auto& cols = model.Columns(triad);
    if (cols.size() > kMaxTriadColumns) return "a triad depends on more than 64 coefficients";
    for (size_t k = 0; k < cols.size(); ++k)
      if (cols[k] >= np || (k > 0 && cols[k] <= cols[k - 1]))
        return "a triad's column list is not ascending within the coefficient count";
  }
  return "";
}

template <class M>
struct ModelTable {
  using I = Instance<M>;
  static const M& Model(const void* p) { return static_cast<const I*>(p)->model; }

  // Any exception, of any type, becomes nullptr and a message.
  static void* Create(const incal_option* options, size_t n, char* err, size_t err_len) noexcept {
    void* created = nullptr;
    const int failed = Guard(
        [&] {
          std::unique_ptr<I> inst(new I(Options(options, n)));
          const std::string problem = CheckTables(inst->model);
          if (!problem.empty()) throw std::logic_error("model plugin is inconsistent: " + problem);
          created = inst.release();
        },
        err, err_len);
    return failed ? nullptr : created;
  }
  // The entries without an error return are noexcept: a model that throws
  // from one of them ends the process here instead of unwinding through C.
  static void Destroy(void* p) noexcept { delete static_cast<I*>(p); }
  static uint32_t Triads(const void* p) noexcept { return Model(p).Triads(); }
  static size_t NumParameters(const void* p) noexcept { return Model(p).Coefficients().size(); }
  static const char* ParameterName(const void* p, size_t i) noexcept {
    return Model(p).Coefficients()[i].name.c_str();
  }
  static int ParameterGroup(const void* p, size_t i) noexcept { return Model(p).Coefficients()[i].group; }
  static int ParameterKind(const void* p, size_t i) noexcept { return Model(p).Coefficients()[i].kind; }
  static int ParameterAxis(const void* p, size_t i) noexcept { return Model(p).Coefficients()[i].axis; }
  static size_t TriadColumns(const void* p, int triad, const size_t** indices) noexcept {
    const auto& cols = Model(p).Columns(triad);
    *indices = cols.data();
    return cols.size();
  }
  static size_t NumConstants(const void* p) noexcept {
    return static_cast<const I*>(p)->constant_names.size();
  }
  static const char* ConstantName(const void* p, size_t i) noexcept {
    return static_cast<const I*>(p)->constant_names[i].c_str();
  }
  static int Prepare(void* p, const double* rg, const double* rb, size_t n, char* err,
                     size_t err_len) noexcept {
    return Guard([&] { static_cast<I*>(p)->model.Prepare(rg, rb, n); }, err, err_len);
  }
  static void GetConstants(const void* p, double* values) noexcept {
    std::vector<double> c = Model(p).Constants();
    for (size_t i = 0; i < c.size(); ++i) values[i] = c[i];
  }
  static int SetConstants(void* p, const double* values, char* err, size_t err_len) noexcept {
    return Guard([&] { static_cast<I*>(p)->model.SetConstants(values); }, err, err_len);
  }
  static void Nominal(const void* p, double sg, double sb, double* params) noexcept {
    Model(p).Nominal(sg, sb, params);
  }
  static int Evaluate(const void* p, const incal_model_eval* r, char* err, size_t err_len) noexcept {
    return Guard(
        [&] {
          const M& m = Model(p);
          if constexpr (M::kHasAnalyticJacobian) {
            if (m.EvaluateAnalytic(*r)) return;
          }
          EvaluateWithJets(m, *r);
        },
        err, err_len);
  }

  static int LinearInParameters(const void*) noexcept { return M::kLinearInParameters ? 1 : 0; }

  static int NormalForm(const void* p, const double* params, incal_normal_form* out, char* err,
                        size_t err_len) noexcept {
    return Guard(
        [&] {
          if constexpr (M::kHasNormalForm) {
            *out = incal_normal_form{};
            Model(p).NormalForm(params, out);
          }
        },
        err, err_len);
  }

  static const incal_model_api* Api() {
    static const incal_model_api api = {
        Create,        Destroy,       Triads,       NumParameters, ParameterName, ParameterGroup,
        ParameterKind, ParameterAxis, TriadColumns, NumConstants,  ConstantName,  Prepare,
        GetConstants,  SetConstants,  Nominal,      Evaluate,      LinearInParameters,
        M::kHasNormalForm ? NormalForm : nullptr};
    return &api;
  }
};

}  // namespace internal
}  // namespace sdk
}  // namespace incal

// Defines the plugin entry point for model class M.
#define INCAL_MODEL_PLUGIN(M, NAME, DESCRIPTION, OPTION_NAMES, OPTIONS_HELP)               \
  extern "C" INCAL_PLUGIN_EXPORT const incal_plugin* incal_plugin_entry(void) {            \
    static const incal_plugin plugin = {                                                   \
        INCAL_PLUGIN_ABI_VERSION, (uint32_t)sizeof(incal_plugin), INCAL_PLUGIN_MODEL, NAME, \
        DESCRIPTION,              OPTION_NAMES,                   OPTIONS_HELP,             \
        incal::sdk::internal::ModelTable<M>::Api(), nullptr, INCAL_CONCURRENCY_REENTRANT, nullptr, \
        INCAL_PLUGIN_ABI_MINOR_VERSION};                                                    \
    return &plugin;                                                                        \
  }

#endif  // INCAL_MODEL_SDK_H_
