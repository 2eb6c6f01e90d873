#include "args.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <thread>

namespace incal {
namespace cli {

Args::Args(const std::string& command, const std::vector<std::string>& argv,
           const std::set<std::string>& value_options, const std::set<std::string>& flags)
    : command_(command) {
  for (size_t i = 0; i < argv.size(); ++i) {
    std::string a = argv[i];
    if (a.rfind("--", 0) != 0 || a == "--") {
      positionals_.push_back(a);
      continue;
    }
    std::string value;
    bool inline_value = false;
    const size_t eq = a.find('=');
    if (eq != std::string::npos && value_options.count(a.substr(0, eq)) && a.substr(0, eq) != "--set") {
      value = a.substr(eq + 1);
      a = a.substr(0, eq);
      inline_value = true;
    }
    if (flags.count(a)) {
      flags_.insert(a);
    } else if (value_options.count(a)) {
      if (!inline_value) {
        if (i + 1 >= argv.size()) throw UsageError("incal " + command_ + ": " + a + " needs a value");
        value = argv[++i];
      }
      values_[a].push_back(value);
    } else {
      std::string known;
      for (const auto& o : value_options) known += " " + o;
      for (const auto& f : flags) known += " " + f;
      throw UsageError("incal " + command_ + ": unknown option " + a + " (known:" + known + ")");
    }
  }
}

std::string Args::Value(const std::string& k) const {
  auto it = values_.find(k);
  return it == values_.end() ? "" : it->second.back();
}

std::vector<std::string> Args::Values(const std::string& k) const {
  auto it = values_.find(k);
  return it == values_.end() ? std::vector<std::string>{} : it->second;
}

void Args::ExpectPositionals(size_t n, const std::string& usage) const {
  if (positionals_.size() != n)
    throw UsageError("incal " + command_ + ": expected " + std::to_string(n) + " argument" + (n == 1 ? "" : "s") +
                     "; usage: " + usage);
}

int Args::Jobs() const {
  if (!Has("--jobs")) return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const std::string v = Value("--jobs");
  char* end = nullptr;
  const long n = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || n < 1 || n > 1024)
    throw UsageError("incal " + command_ + ": --jobs " + v + ": expected a whole number from 1 to 1024");
  return static_cast<int>(n);
}

double Args::Number(const std::string& flag, double lo, double hi) const {
  const std::string v = Value(flag);
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || !(x >= lo && x <= hi)) {
    char range[64];
    std::snprintf(range, sizeof range, "from %g to %g", lo, hi);
    throw UsageError("incal " + command_ + ": " + flag + " " + v + ": expected a number " + range);
  }
  return x;
}

}  // namespace cli
}  // namespace incal
