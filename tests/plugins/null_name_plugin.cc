// A deliberately buggy plugin: its table is complete, but it returns NULL
// for a coefficient name. What the host then meets is an unexpected
// exception, which incal must report as an internal error (exit 5), not as
// a fit that did not converge.
#include "incal/plugin_abi.h"

namespace {
void* Create(const incal_option*, size_t, char*, size_t) { static int instance; return &instance; }
void Destroy(void*) {}
uint32_t Triads(const void*) { return 3u; }
size_t One(const void*) { return 1; }
size_t Zero(const void*) { return 0; }
const char* NullName(const void*, size_t) { return nullptr; }
int Int(const void*, size_t) { return 0; }
size_t Columns(const void*, int, const size_t** idx) { static const size_t c[1] = {0}; *idx = c; return 1; }
int Prepare(void*, const double*, const double*, size_t, char*, size_t) { return 0; }
void Get(const void*, double*) {}
int Set(void*, const double*, char*, size_t) { return 0; }
void Nominal(const void*, double, double, double* p) { p[0] = 1; }
int Evaluate(const void*, const incal_model_eval*, char*, size_t) { return 0; }
}  // namespace

extern "C" INCAL_PLUGIN_EXPORT const incal_plugin* incal_plugin_entry(void) {
  static const incal_model_api api = {Create,  Destroy, Triads, One,     NullName, Int, Int, Int,  Columns,
                                      Zero,    NullName, Prepare, Get,   Set,      Nominal, Evaluate, nullptr, nullptr};
  static const incal_plugin plugin = {INCAL_PLUGIN_ABI_VERSION, sizeof(incal_plugin), INCAL_PLUGIN_MODEL,
                                      "nullname", "buggy on purpose", nullptr, nullptr, &api, nullptr, INCAL_CONCURRENCY_REENTRANT, nullptr,
                                      INCAL_PLUGIN_ABI_MINOR_VERSION};
  return &plugin;
}
