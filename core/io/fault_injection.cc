#include "io/fault_injection.h"

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string>

namespace incal {
namespace internal {
namespace {

struct Plan {
  std::string op, action;
  long n = 0;
  long count = 0;
};

Plan* ReadPlan() {
  const char* spec = std::getenv("INCAL_FAULT_INJECT");
  if (spec == nullptr || *spec == '\0') return nullptr;
  static Plan plan;
  const std::string s = spec;
  const size_t a = s.find(':'), b = s.rfind(':');
  if (a == std::string::npos || b == a) return nullptr;
  plan.op = s.substr(0, a);
  plan.n = std::atol(s.substr(a + 1, b - a - 1).c_str());
  plan.action = s.substr(b + 1);
  return &plan;
}

}  // namespace

bool InjectFault(const char* op) {
  static Plan* plan = ReadPlan();
  if (plan == nullptr || plan->op != op) return false;
  static std::mutex m;
  std::lock_guard<std::mutex> lock(m);
  if (++plan->count != plan->n) return false;
  if (plan->action == "kill") std::raise(SIGKILL);
  if (plan->action == "sigint") {  // a Ctrl-C at a known point; the call itself goes ahead
    std::raise(SIGINT);
    return false;
  }
  errno = EIO;
  return true;
}

}  // namespace internal
}  // namespace incal
