#include "base/warnings.h"

#include <cstdio>
#include <mutex>
#include <set>
#include <utility>

namespace incal {
namespace {

struct WarningState {
  std::mutex mutex;
  WarningHandler handler;
  std::set<std::string> given;
};

WarningState& State() {
  static WarningState* state = new WarningState;  // never destroyed: warnings may come from static destructors
  return *state;
}

}  // namespace

WarningHandler SetWarningHandler(WarningHandler handler) {
  WarningState& s = State();
  std::lock_guard<std::mutex> lock(s.mutex);
  std::swap(s.handler, handler);
  return handler;
}

void Warn(const std::string& message) {
  WarningState& s = State();
  std::lock_guard<std::mutex> lock(s.mutex);
  if (!s.given.insert(message).second) return;
  if (s.handler)
    s.handler(message);
  else
    std::fprintf(stderr, "incal: warning: %s\n", message.c_str());
}

}  // namespace incal
