// A test-only model as a plugin built for plugin interface 2.0 would be:
// its description ends before abi_minor (struct_size). It is the gravity
// triad's scale and bias (6 coefficients). Its table's normal_form entry,
// which a 2.0 plugin would not have, aborts: the host must never read it.
#include <cstddef>
#include <cstdlib>
#include <string>
#include <vector>

#include "incal/model_sdk.h"

class Abi20Model : public incal::sdk::ModelBase {
 public:
  explicit Abi20Model(const incal::sdk::Options&) {
    for (int a = 0; a < 3; ++a)
      coefficients_.push_back({std::string("K_G") + "xyz"[a], INCAL_GROUP_GRAVITY, INCAL_KIND_SCALE, a});
    for (int a = 0; a < 3; ++a)
      coefficients_.push_back({std::string("B_G") + "xyz"[a], INCAL_GROUP_GRAVITY, INCAL_KIND_BIAS, a});
    for (size_t i = 0; i < 6; ++i) columns_.push_back(i);
  }
  uint32_t Triads() const { return INCAL_TRIAD_BIT(INCAL_TRIAD_GRAVITY); }
  const std::vector<incal::sdk::Coefficient>& Coefficients() const { return coefficients_; }
  const std::vector<size_t>& Columns(int) const { return columns_; }
  void Nominal(double scale_g, double, double* p) const {
    for (int i = 0; i < 6; ++i) p[i] = i < 3 ? scale_g : 0.0;
  }
  template <typename T>
  void Correct(int, const T* c, const double* raw, T* out) const {
    for (int i = 0; i < 3; ++i) out[i] = c[i] * raw[i] + c[3 + i];
  }

 private:
  std::vector<incal::sdk::Coefficient> coefficients_;
  std::vector<size_t> columns_;
};

namespace {
int AbortIfCalled(const void*, const double*, incal_normal_form*, char*, size_t) { std::abort(); }
}  // namespace

extern "C" INCAL_PLUGIN_EXPORT const incal_plugin* incal_plugin_entry(void) {
  static incal_model_api api = *incal::sdk::internal::ModelTable<Abi20Model>::Api();
  api.normal_form = AbortIfCalled;
  static const char* const kOptions[] = {nullptr};
  static const incal_plugin plugin = {INCAL_PLUGIN_ABI_VERSION,
                                      static_cast<uint32_t>(offsetof(incal_plugin, abi_minor)),
                                      INCAL_PLUGIN_MODEL,
                                      "test-abi-2-0",
                                      "test only: a model plugin built for plugin interface 2.0",
                                      kOptions,
                                      "",
                                      &api,
                                      nullptr,
                                      INCAL_CONCURRENCY_REENTRANT,
                                      nullptr,
                                      99u};  // past its struct_size: never read
  return &plugin;
}
