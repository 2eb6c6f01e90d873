#include "progress_throttle.h"

#include <unistd.h>

#include <cstdio>

namespace incal {
namespace cli {

ProgressThrottle::ProgressThrottle(bool quiet, std::chrono::milliseconds terminal_interval)
    : quiet_(quiet),
      terminal_(isatty(fileno(stderr)) != 0),
      interval_(terminal_ ? terminal_interval : std::chrono::milliseconds(5000)),
      last_(std::chrono::steady_clock::now()) {}

bool ProgressThrottle::Due(bool last) {
  if (quiet_) return false;
  const auto now = std::chrono::steady_clock::now();
  if (!last && now - last_ < interval_) return false;
  last_ = now;
  return true;
}

}  // namespace cli
}  // namespace incal
