// Solver plugin SDK (header-only): the C glue around a solver written in
// C++. A solver plugin provides two functions that may throw anything:
//
//   // Checks option values (keys are already checked against option_names).
//   void Validate(const incal::sdk::Options& options);
//   // Minimises from x (in/out) and fills the summary, whatever its status.
//   // Throw only for misuse (bounds it cannot honour, a bad option); the
//   // host reports the message as "solver '<name>' refused the problem".
//   void Solve(const incal_problem& problem, const incal::sdk::Options& options, double* x,
//              incal_solve_summary* summary);
//
// and then
//
//   INCAL_SOLVER_PLUGIN("name", "description", option_names, "help", supports_bounds, Validate, Solve)
//
// The glue (SolverTable) catches every exception at the C boundary, as the
// model glue does, so a solver never writes a try block of its own.
#ifndef INCAL_SOLVER_SDK_H_
#define INCAL_SOLVER_SDK_H_

#include <cstddef>

#include "incal/plugin_abi.h"
#include "incal/sdk_options.h"

namespace incal {
namespace sdk {

using SolverValidateFn = void (*)(const Options& options);
using SolverSolveFn = void (*)(const incal_problem& problem, const Options& options, double* x,
                               incal_solve_summary* summary);

template <SolverValidateFn kValidate, SolverSolveFn kSolve>
struct SolverTable {
  static int Validate(const incal_option* options, size_t n, char* err, size_t err_len) noexcept {
    return Guard([&] { kValidate(Options(options, n)); }, err, err_len);
  }
  static int Solve(const incal_problem* problem, const incal_option* options, size_t n, double* x,
                   incal_solve_summary* summary, char* err, size_t err_len) noexcept {
    return Guard([&] { kSolve(*problem, Options(options, n), x, summary); }, err, err_len);
  }
};

}  // namespace sdk
}  // namespace incal

// Defines the plugin entry point for a solver (reentrant: see plugin_abi.h).
#define INCAL_SOLVER_PLUGIN(NAME, DESCRIPTION, OPTION_NAMES, OPTIONS_HELP, SUPPORTS_BOUNDS, VALIDATE, SOLVE) \
  INCAL_SOLVER_PLUGIN_WITH(NAME, DESCRIPTION, OPTION_NAMES, OPTIONS_HELP, SUPPORTS_BOUNDS, VALIDATE, SOLVE,   \
                           INCAL_CONCURRENCY_REENTRANT, nullptr)

// The same with a declared concurrency (INCAL_CONCURRENCY_SERIAL for a
// solver built on a library that is not thread-safe) and the options it
// renamed (NULL-terminated pairs "old", "new", or nullptr; see
// incal_plugin.renamed_options).
#define INCAL_SOLVER_PLUGIN_WITH(NAME, DESCRIPTION, OPTION_NAMES, OPTIONS_HELP, SUPPORTS_BOUNDS, VALIDATE, SOLVE,   \
                                 CONCURRENCY, RENAMED_OPTIONS)                                                     \
  extern "C" INCAL_PLUGIN_EXPORT const incal_plugin* incal_plugin_entry(void) {                                    \
    using Table = incal::sdk::SolverTable<VALIDATE, SOLVE>;                                                         \
    static const incal_solver_api api = {SUPPORTS_BOUNDS, Table::Validate, Table::Solve};                           \
    static const incal_plugin plugin = {INCAL_PLUGIN_ABI_VERSION,                                                   \
                                        (uint32_t)sizeof(incal_plugin),                                             \
                                        INCAL_PLUGIN_SOLVER,                                                        \
                                        NAME,                                                                       \
                                        DESCRIPTION,                                                                \
                                        OPTION_NAMES,                                                               \
                                        OPTIONS_HELP,                                                               \
                                        nullptr,                                                                    \
                                        &api,                                                                       \
                                        CONCURRENCY,                                                                \
                                        RENAMED_OPTIONS,                                                            \
                                        INCAL_PLUGIN_ABI_MINOR_VERSION};                                            \
    return &plugin;                                                                                                 \
  }

#endif  // INCAL_SOLVER_SDK_H_
