// When a command's next progress line is due on stderr: every
// `terminal_interval` on a terminal, every 5 s elsewhere (logs), the last
// one always, never with --quiet. One rule for every long command.
#ifndef INCAL_CLI_PROGRESS_THROTTLE_H_
#define INCAL_CLI_PROGRESS_THROTTLE_H_

#include <chrono>

namespace incal {
namespace cli {

class ProgressThrottle {
 public:
  ProgressThrottle(bool quiet, std::chrono::milliseconds terminal_interval);
  // True (and the clock restarted) when a line should be printed now.
  bool Due(bool last = false);
  bool terminal() const { return terminal_; }

 private:
  bool quiet_, terminal_;
  std::chrono::milliseconds interval_;
  std::chrono::steady_clock::time_point last_;
};

}  // namespace cli
}  // namespace incal

#endif  // INCAL_CLI_PROGRESS_THROTTLE_H_
