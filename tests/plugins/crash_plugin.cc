// A deliberately broken plugin whose initialisation faults while it is
// being opened, as a corrupt library does inside dlopen. `incal plugins`
// must report it (it probes each library in a child process) and go on.
#include <csignal>

#include "incal/plugin_abi.h"

__attribute__((constructor)) static void FaultWhileLoading() { std::raise(SIGSEGV); }

extern "C" INCAL_PLUGIN_EXPORT const incal_plugin* incal_plugin_entry(void) { return nullptr; }
