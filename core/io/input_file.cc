#include "io/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "base/errors.h"

namespace incal {
namespace {

[[noreturn]] void Fail(bool config, const std::string& message) {
  if (config) throw ConfigError(message);
  throw DataError(message);
}

const char* FileType(mode_t m) {
  if (S_ISDIR(m)) return "a directory";
  if (S_ISFIFO(m)) return "a FIFO (named pipe)";
  if (S_ISCHR(m)) return "a character device";
  if (S_ISBLK(m)) return "a block device";
  if (S_ISSOCK(m)) return "a socket";
  return "not a regular file";
}

// Opens without blocking (a FIFO would wait for a writer) and checks the
// opened file itself.
int OpenChecked(const std::string& path, uint64_t max_bytes, const std::string& what, bool config) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) Fail(config, path + ": cannot open " + what + ": " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    const std::string type = ::fstat(fd, &st) == 0 ? FileType(st.st_mode) : std::strerror(errno);
    ::close(fd);
    Fail(config, path + ": " + what + " must be a regular file; this is " + type);
  }
  if (static_cast<uint64_t>(st.st_size) > max_bytes) {
    ::close(fd);
    Fail(config, path + ": " + what + " is " + std::to_string(st.st_size) + " bytes, more than the limit of " +
                     std::to_string(max_bytes) + (config ? "" : " (raise it with dataset.max_mb)"));
  }
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
  return fd;
}

}  // namespace

std::string ReadInputFile(const std::string& path, uint64_t max_bytes, const std::string& what, bool config) {
  const int fd = OpenChecked(path, max_bytes, what, config);
  std::string out;
  char buf[65536];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const std::string why = std::strerror(errno);
      ::close(fd);
      Fail(config, path + ": cannot read " + what + ": " + why);
    }
    if (n == 0) break;
    out.append(buf, static_cast<size_t>(n));
    if (out.size() > max_bytes) {
      ::close(fd);
      Fail(config, path + ": " + what + " grew past the limit of " + std::to_string(max_bytes) + " bytes while read");
    }
  }
  ::close(fd);
  return out;
}

InputLines::InputLines(const std::string& path, uint64_t max_bytes, const std::string& what)
    : path_(path), what_(what), max_bytes_(max_bytes), fd_(OpenChecked(path, max_bytes, what, false)) {}

uint64_t InputLines::SizeHint() const {
  struct stat st {};
  return ::fstat(fd_, &st) == 0 && S_ISREG(st.st_mode) ? static_cast<uint64_t>(st.st_size) : 0;
}

InputLines::~InputLines() {
  if (fd_ >= 0) ::close(fd_);
}

bool InputLines::Fill() {
  if (eof_) return false;
  if (pos_ > 0) {
    buffer_.erase(0, pos_);
    pos_ = 0;
  }
  char buf[1 << 16];
  ssize_t n;
  do {
    n = ::read(fd_, buf, sizeof buf);
  } while (n < 0 && errno == EINTR);
  if (n < 0) throw DataError(path_ + ": cannot read " + what_ + ": " + std::strerror(errno));
  if (n == 0) {
    eof_ = true;
    return false;
  }
  total_ += static_cast<uint64_t>(n);
  if (total_ > max_bytes_)
    throw DataError(path_ + ": " + what_ + " grew past the limit of " + std::to_string(max_bytes_) +
                    " bytes while read");
  buffer_.append(buf, static_cast<size_t>(n));
  return true;
}

bool TextLines::Next(std::string* line) {
  if (pos_ >= text_.size()) return false;
  const size_t nl = text_.find('\n', pos_);
  const size_t end = nl == std::string::npos ? text_.size() : nl;
  line->assign(text_, pos_, end - pos_);
  pos_ = end + 1;
  return true;
}

bool InputLines::Next(std::string* line) {
  for (;;) {
    const size_t nl = buffer_.find('\n', pos_);
    if (nl != std::string::npos) {
      line->assign(buffer_, pos_, nl - pos_);
      pos_ = nl + 1;
      return true;
    }
    if (!Fill()) {
      if (pos_ >= buffer_.size()) return false;
      line->assign(buffer_, pos_, std::string::npos);
      pos_ = buffer_.size();
      return true;
    }
  }
}

}  // namespace incal
