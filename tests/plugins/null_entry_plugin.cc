// A deliberately broken plugin: a model function table with NULL where an
// entry is required (evaluate, nominal). The loader must refuse it by name,
// never call through it.
#include "incal/plugin_abi.h"

namespace {
void* Create(const incal_option*, size_t, char*, size_t) { static int instance; return &instance; }
void Destroy(void*) {}
uint32_t Triads(const void*) { return 3u; }
size_t Zero(const void*) { return 0; }
const char* Name(const void*, size_t) { return "x"; }
int Int(const void*, size_t) { return 0; }
size_t Columns(const void*, int, const size_t** idx) { *idx = nullptr; return 0; }
int Prepare(void*, const double*, const double*, size_t, char*, size_t) { return 0; }
void Get(const void*, double*) {}
int Set(void*, const double*, char*, size_t) { return 0; }
}  // namespace

extern "C" INCAL_PLUGIN_EXPORT const incal_plugin* incal_plugin_entry(void) {
  static const incal_model_api api = {Create, Destroy, Triads,  Zero, Name,    Int, Int,    Int,
                                      Columns, Zero,   Name,    Prepare, Get, Set, nullptr, nullptr, nullptr, nullptr};
  static const incal_plugin plugin = {INCAL_PLUGIN_ABI_VERSION, sizeof(incal_plugin), INCAL_PLUGIN_MODEL,
                                      "nullentry", "broken on purpose", nullptr, nullptr, &api, nullptr, INCAL_CONCURRENCY_REENTRANT, nullptr,
                                      INCAL_PLUGIN_ABI_MINOR_VERSION};
  return &plugin;
}
