// Error types and the exit codes they map to (docs/formats.md, "Exit codes").
#ifndef INCAL_ERRORS_H_
#define INCAL_ERRORS_H_

#include <stdexcept>
#include <string>

namespace incal {

enum ExitCode {
  kExitSuccess = 0,
  kExitNotConverged = 1,  // the fit ran but did not converge or is rank-deficient
  kExitUsage = 2,         // usage or config error
  kExitData = 3,          // input data error
  kExitPlugin = 4,        // plugin load error
  kExitInternal = 5,      // an unexpected exception: a bug in incal or a plugin, to be reported
  kExitOutput = 6,        // outputs could not be written (I/O error, lock held, foreign files)
  kExitCertificateFailed = 7,  // the fit is usable but the tool fails its certificate (a term or the field QC)
};

// Base of every error incal reports to a user; the message names the place
// (file, line, column or config key) and what was expected.
class Error : public std::runtime_error {
 public:
  Error(ExitCode code, const std::string& message) : std::runtime_error(message), code_(code) {}
  ExitCode code() const { return code_; }

 private:
  ExitCode code_;
};

class UsageError : public Error {
 public:
  explicit UsageError(const std::string& m) : Error(kExitUsage, m) {}
};
class ConfigError : public Error {
 public:
  explicit ConfigError(const std::string& m) : Error(kExitUsage, m) {}
};
class DataError : public Error {
 public:
  explicit DataError(const std::string& m) : Error(kExitData, m) {}
};
class PluginError : public Error {
 public:
  explicit PluginError(const std::string& m) : Error(kExitPlugin, m) {}
};
class OutputError : public Error {
 public:
  explicit OutputError(const std::string& m) : Error(kExitOutput, m) {}
};

// A fit stopped because FitConfig::stop_requested said so (Python's Ctrl-C).
// Not an Error: code that turns a failed part of a job into data (a
// candidate threshold, a compare variant, a batch dataset) must let it
// through.
class Interrupted : public std::runtime_error {
 public:
  Interrupted() : std::runtime_error("interrupted") {}
};

}  // namespace incal

#endif  // INCAL_ERRORS_H_
