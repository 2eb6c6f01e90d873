#include "plugin_host/solver.h"

#include "base/errors.h"
#include "plugin_host/model.h"

namespace incal {

Solver::Solver(const LoadedPlugin& plugin, const OptionList& options, const std::string& path)
    : plugin_(plugin.plugin), options_(RenameDeprecatedOptions(*plugin.plugin, options, path)) {
  CheckPluginOptionKeys(*plugin_, options_, path);
  std::vector<incal_option> c = ToCOptions(options_);
  char err[1024] = "";
  const auto serial = SerialLock(plugin_);
  if (plugin_->solver->validate_options && plugin_->solver->validate_options(c.data(), c.size(), err, sizeof err) != 0)
    throw ConfigError(path + "." + std::string(err));
}

incal_solve_summary Solver::Solve(const incal_problem& problem, double* x) const {
  std::vector<incal_option> c = ToCOptions(options_);
  incal_solve_summary s{};
  char err[1024] = "";
  const auto serial = SerialLock(plugin_);
  if (plugin_->solver->solve(&problem, c.data(), c.size(), x, &s, err, sizeof err) != 0)
    throw Error(kExitNotConverged, "solver '" + name() + "' refused the problem: " + err);
  return s;
}

}  // namespace incal
