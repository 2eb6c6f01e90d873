// A deliberately broken plugin: built for a plugin interface version that
// does not exist. The loader must refuse it and name both versions.
#include "incal/plugin_abi.h"

extern "C" INCAL_PLUGIN_EXPORT const incal_plugin* incal_plugin_entry(void) {
  static const incal_plugin plugin = {999u, sizeof(incal_plugin), INCAL_PLUGIN_MODEL, "badabi", "broken on purpose",
                                      nullptr, nullptr, nullptr, nullptr, INCAL_CONCURRENCY_REENTRANT, nullptr, 0u};
  return &plugin;
}
