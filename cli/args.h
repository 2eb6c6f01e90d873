// Command-line arguments of one subcommand: positionals, `--flag`,
// `--key VALUE` (repeatable), with errors that say what was expected.
#ifndef INCAL_CLI_ARGS_H_
#define INCAL_CLI_ARGS_H_

#include <map>
#include <set>
#include <string>
#include <vector>

#include "base/errors.h"

namespace incal {
namespace cli {

class Args {
 public:
  // value_options take a value; flags do not. Anything else starting with
  // "--" is a usage error naming the command.
  Args(const std::string& command, const std::vector<std::string>& argv, const std::set<std::string>& value_options,
       const std::set<std::string>& flags);

  bool Flag(const std::string& f) const { return flags_.count(f) != 0; }
  bool Has(const std::string& k) const { return values_.count(k) != 0; }
  std::string Value(const std::string& k) const;  // last given
  std::vector<std::string> Values(const std::string& k) const;
  const std::vector<std::string>& positionals() const { return positionals_; }
  // --jobs N (1 to 1024), or the hardware threads when it is not given.
  int Jobs() const;
  // The number after `flag`, which must lie in [lo, hi]; a usage error otherwise.
  double Number(const std::string& flag, double lo, double hi) const;
  // Exactly n positionals or a usage error mentioning `usage`.
  void ExpectPositionals(size_t n, const std::string& usage) const;

 private:
  std::string command_;
  std::vector<std::string> positionals_;
  std::set<std::string> flags_;
  std::map<std::string, std::vector<std::string>> values_;
};

}  // namespace cli
}  // namespace incal

#endif  // INCAL_CLI_ARGS_H_
