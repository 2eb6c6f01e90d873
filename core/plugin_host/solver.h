// A solver plugin seen from C++: validates its options up front and turns
// misuse into exceptions. A solve itself always returns a summary, whatever
// its status.
#ifndef INCAL_SOLVER_H_
#define INCAL_SOLVER_H_

#include <string>

#include "incal/plugin_abi.h"
#include "plugin_host/plugin_options.h"
#include "plugin_host/plugin_registry.h"

namespace incal {

class Solver {
 public:
  Solver(const LoadedPlugin& plugin, const OptionList& options, const std::string& path);
  std::string name() const { return plugin_->name; }
  bool supports_bounds() const { return plugin_->solver->supports_bounds != 0; }
  incal_solve_summary Solve(const incal_problem& problem, double* x) const;

 private:
  const incal_plugin* plugin_;  // in the library, which the registry keeps open: it outlives the Solver
  OptionList options_;
};

}  // namespace incal

#endif  // INCAL_SOLVER_H_
