// Solver plugin SDK (header-only): the C glue around a solver written in
// C++. A solver plugin provides
//   int Validate(const incal_option*, size_t, char* err, size_t err_len);
//   int Solve(const incal_problem*, const incal_option*, size_t, double* x,
//             incal_solve_summary*, char* err, size_t err_len);
// (usually with incal::sdk::Guard around the body) and then
//   INCAL_SOLVER_PLUGIN("name", "description", option_names, "help", supports_bounds, Validate, Solve)
#ifndef INCAL_SOLVER_SDK_H_
#define INCAL_SOLVER_SDK_H_

#include <exception>

#include "incal/plugin_abi.h"
#include "incal/sdk_options.h"

// Defines the plugin entry point for a solver (reentrant: see plugin_abi.h).
#define INCAL_SOLVER_PLUGIN(NAME, DESCRIPTION, OPTION_NAMES, OPTIONS_HELP, SUPPORTS_BOUNDS, VALIDATE, SOLVE) \
  INCAL_SOLVER_PLUGIN_WITH_CONCURRENCY(NAME, DESCRIPTION, OPTION_NAMES, OPTIONS_HELP, SUPPORTS_BOUNDS, VALIDATE, \
                                       SOLVE, INCAL_CONCURRENCY_REENTRANT)

// The same with a declared concurrency (INCAL_CONCURRENCY_SERIAL for a
// solver built on a library that is not thread-safe).
#define INCAL_SOLVER_PLUGIN_WITH_CONCURRENCY(NAME, DESCRIPTION, OPTION_NAMES, OPTIONS_HELP, SUPPORTS_BOUNDS, VALIDATE, \
                                             SOLVE, CONCURRENCY)                                                     \
  extern "C" INCAL_PLUGIN_EXPORT const incal_plugin* incal_plugin_entry(void) {                                     \
    static const incal_solver_api api = {SUPPORTS_BOUNDS, VALIDATE, SOLVE};                                          \
    static const incal_plugin plugin = {INCAL_PLUGIN_ABI_VERSION,                                                    \
                                        (uint32_t)sizeof(incal_plugin),                                              \
                                        INCAL_PLUGIN_SOLVER,                                                         \
                                        NAME,                                                                        \
                                        DESCRIPTION,                                                                 \
                                        OPTION_NAMES,                                                                \
                                        OPTIONS_HELP,                                                                \
                                        nullptr,                                                                     \
                                        &api,                                                                        \
                                        CONCURRENCY};                                                                \
    return &plugin;                                                                                                  \
  }

#endif  // INCAL_SOLVER_SDK_H_
