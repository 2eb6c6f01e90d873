#include "incal/atomic_output.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "incal/errors.h"

namespace incal {
namespace fs = std::filesystem;

AtomicOutputSet::~AtomicOutputSet() {
  if (committed_) return;
  for (const auto& e : entries_)
    if (!e.temp.empty()) std::remove(e.temp.c_str());
}

void AtomicOutputSet::Add(const std::string& path, const std::string& content) {
  entries_.push_back({path, "", content});
}

void AtomicOutputSet::Commit() {
  for (auto& e : entries_) {
    fs::path p(e.path);
    std::error_code ec;
    if (p.has_parent_path()) fs::create_directories(p.parent_path(), ec);
    if (ec) throw UsageError(e.path + ": cannot create the output folder: " + ec.message());
    e.temp = (p.parent_path() / ("." + p.filename().string() + ".incomplete." + std::to_string(getpid()))).string();
    const int fd = ::open(e.temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0) throw UsageError(e.path + ": cannot write: " + std::strerror(errno));
    size_t done = 0;
    while (done < e.content.size()) {
      const ssize_t w = ::write(fd, e.content.data() + done, e.content.size() - done);
      if (w < 0) {
        if (errno == EINTR) continue;
        const std::string why = std::strerror(errno);
        ::close(fd);
        throw UsageError(e.path + ": cannot write: " + why);
      }
      done += static_cast<size_t>(w);
    }
    ::fsync(fd);
    ::close(fd);
  }
  for (auto& e : entries_)
    if (std::rename(e.temp.c_str(), e.path.c_str()) != 0)
      throw UsageError(e.path + ": cannot rename the finished file into place: " + std::strerror(errno));
  committed_ = true;
}

}  // namespace incal
