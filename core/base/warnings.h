// Warnings the library gives without failing (a deprecated option name):
// each distinct message once per process, to a handler that is stderr
// ("incal: warning: ...") unless a host sets its own.
#ifndef INCAL_WARNINGS_H_
#define INCAL_WARNINGS_H_

#include <functional>
#include <string>

namespace incal {

using WarningHandler = std::function<void(const std::string& message)>;

// Replaces the handler (an empty one restores stderr); returns the previous.
// Thread-safe; the handler is called under a lock, one message at a time.
WarningHandler SetWarningHandler(WarningHandler handler);

// Passes `message` to the handler unless it was given before in this process.
void Warn(const std::string& message);

}  // namespace incal

#endif  // INCAL_WARNINGS_H_
