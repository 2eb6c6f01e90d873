#include "io/output_set.h"

#include <dirent.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <random>

#include <yaml-cpp/yaml.h>

#include "base/errors.h"
#include "base/json_writer.h"
#include "base/sha256.h"
#include "incal/version.h"
#include "io/fault_injection.h"
#include "io/input_file.h"
#include "io/writeback_starter.h"
#include "io/yaml_util.h"

namespace incal {
namespace fs = std::filesystem;
using internal::InjectFault;

namespace {

[[noreturn]] void Fail(const std::string& what) {
  throw OutputError(what + ": " + std::strerror(errno) + "; the previous outputs, if any, are unchanged");
}

// The directory that holds `path` and the name in it.
void Split(const std::string& path, std::string* parent, std::string* name) {
  const fs::path p = fs::path(path).lexically_normal();
  fs::path n = p.filename();
  fs::path d = p.parent_path();
  if (n.empty()) {  // "out/" -> "out"
    n = d.filename();
    d = d.parent_path();
  }
  *parent = d.empty() ? "." : d.string();
  *name = n.string();
}

// Holds the writer's lock for `name` in `parent` while alive.
// A lock file this run created is removed again unless the run wrote
// something (Kept): a refused run leaves nothing behind. Since a lock file
// can so disappear, a lock counts only while its path still names the file
// locked; otherwise the file is opened again.
class Lock {
 public:
  Lock(const std::string& parent, const std::string& name, const std::string& target) {
    path_ = parent + "/." + name + ".incal-lock";
    for (;;) {
      fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
      created_ = fd_ >= 0;
      if (!created_ && errno == EEXIST) fd_ = ::open(path_.c_str(), O_RDWR | O_NOFOLLOW | O_CLOEXEC);
      if (fd_ < 0) Fail(path_ + ": cannot open the lock file for " + target);
      if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
        const int e = errno;
        ::close(fd_);
        fd_ = -1;
        if (e == EWOULDBLOCK)
          throw OutputError(target + ": another incal is writing these outputs now (it holds " + path_ +
                            "); nothing was written. Run again when it has finished, or write elsewhere");
        errno = e;
        Fail(path_ + ": cannot lock");
      }
      struct stat held {}, now {};
      if (::fstat(fd_, &held) == 0 && ::lstat(path_.c_str(), &now) == 0 && held.st_ino == now.st_ino &&
          held.st_dev == now.st_dev)
        return;
      ::close(fd_);  // removed by a refused writer meanwhile: try again
      fd_ = -1;
    }
  }
  ~Lock() {
    if (created_) ::unlink(path_.c_str());  // still holding it, so no writer relies on this file
    if (fd_ >= 0) ::close(fd_);
  }
  // Something was written under this lock: its file stays, as every lock file does.
  void Kept() { created_ = false; }

 private:
  std::string path_;
  int fd_ = -1;
  bool created_ = false;
};

void WriteAll(int fd, const std::string& content, const std::string& what) {
  size_t done = 0;
  while (done < content.size()) {
    const ssize_t w = InjectFault("write") ? -1 : ::write(fd, content.data() + done, content.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w < 0) Fail(what + ": cannot write");
    done += static_cast<size_t>(w);
  }
}

void Sync(int fd, const std::string& what) {
  if (InjectFault("fsync") || ::fsync(fd) != 0) Fail(what + ": cannot sync to disk");
}

void SyncDirectory(const std::string& dir) {
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) Fail(dir + ": cannot open the directory to sync it");
  const bool failed = InjectFault("fsync") || ::fsync(fd) != 0;
  const int e = errno;
  ::close(fd);
  errno = e;
  if (failed) Fail(dir + ": cannot sync the directory to disk");
}

struct Written {
  size_t bytes = 0;
  std::string sha256;
  int fd = -1;  // kSyncEach: still open, for SyncAndClose once every file is written
  std::string what;  // its path, for messages
};

// The files of a set are fsynced together after the last is written: the
// first fsync commits the journal for all of them, where one fsync per file
// as it is written made a commit each (8 ms for the first, measured) and
// held up the next file.
void SyncAndClose(std::vector<Written>* files) {
  for (Written& w : *files) {
    if (w.fd < 0) continue;
    const int fd = w.fd;
    w.fd = -1;
    try {
      Sync(fd, w.what);
    } catch (...) {
      ::close(fd);
      throw;
    }
    if (::close(fd) != 0) Fail(w.what + ": cannot close");
  }
}
void CloseAll(std::vector<Written>* files) {
  for (Written& w : *files)
    if (w.fd >= 0) ::close(w.fd), w.fd = -1;
}

// A new file in directory fd `dirfd`, written (from `content`, or piece by
// piece from `produce`) and hashed as it is written; closed, or with
// kSyncEach left open for SyncAndClose.
Written CreateFile(int dirfd, const OutputFile& file, const std::string& what, Durability d) {
  const int fd = InjectFault("open") ? -1
                                     : ::openat(dirfd, file.name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC,
                                                0644);
  if (fd < 0) Fail(what + ": cannot create");
  Written w;
  w.what = what;
  try {
    Sha256 sha;
    internal::WritebackStarter writeback(fd);
    size_t started = 0;  // bytes whose write-back has been asked for
    auto put = [&](const std::string& piece) {
      WriteAll(fd, piece, what);
      sha.Update(piece);
      w.bytes += piece.size();
      // A large streamed file: start writing it back now, so that the fsync
      // at the end waits for the last few megabytes only, not for all of it.
      constexpr size_t kStart = 4 << 20;
      if (d == Durability::kSyncEach && w.bytes - started >= kStart) {
        writeback.Upto(w.bytes);
        started = w.bytes;
      }
    };
    if (file.produce) file.produce(put);
    else put(file.content);
    writeback.Stop();
    w.sha256 = sha.HexDigest();
  } catch (...) {
    ::close(fd);
    throw;
  }
  if (d == Durability::kSyncEach) {
    w.fd = fd;
    return w;
  }
  if (::close(fd) != 0) Fail(what + ": cannot close");
  return w;
}

std::string RandomSuffix() {
  static thread_local std::mt19937_64 rng(std::random_device{}() ^ (uint64_t(::getpid()) << 32));
  char buf[20];
  std::snprintf(buf, sizeof buf, "%012llx", static_cast<unsigned long long>(rng() & 0xffffffffffffull));
  return buf;
}

// Temporaries of earlier runs that died: `.NAME.incal-new-*` and
// `.NAME.incal-old-*` beside the target. Only called with the lock held, so
// no live writer owns them.
// Called with the lock of `name` held, so a temporary of `name` found here
// is a killed writer's. Each parent folder is listed once per process: a
// batch writes thousands of sets into one folder, and listing it for each
// would cost time quadratic in their number. Temporaries are named
// ".NAME.incal-new-XXXXXX" or ".NAME.incal-old-XXXXXX".
void RemoveStaleTemporaries(const std::string& parent, const std::string& name) {
  static std::mutex mutex;
  static std::map<std::string, std::map<std::string, std::vector<std::string>>> listed;  // parent -> name -> entries
  std::vector<std::string> stale;
  {
    std::lock_guard<std::mutex> guard(mutex);
    auto it = listed.find(parent);
    if (it == listed.end()) {
      it = listed.emplace(parent, std::map<std::string, std::vector<std::string>>()).first;
      std::error_code ec;
      for (const auto& e : fs::directory_iterator(parent, ec)) {
        const std::string f = e.path().filename().string();
        for (const char* tag : {".incal-new-", ".incal-old-"}) {
          const size_t at = f.rfind(tag);
          if (f.size() > 1 && f[0] == '.' && at != std::string::npos && at > 1)
            it->second[f.substr(1, at - 1)].push_back(e.path().string());
        }
      }
    }
    auto mine = it->second.find(name);
    if (mine != it->second.end()) {
      stale = std::move(mine->second);
      it->second.erase(mine);
    }
  }
  std::error_code ec;
  for (const auto& path : stale) fs::remove_all(path, ec);
}

std::string ManifestJson(const std::vector<OutputFile>& files, const std::vector<Written>& written) {
  JsonWriter j;
  j.BeginObject().Key("format").Value("incal output set").Key("version").Value(1).Key("incal_version").Value(INCAL_VERSION);
  j.Key("files").BeginArray();
  for (size_t i = 0; i < files.size(); ++i)
    j.BeginObject().Key("name").Value(files[i].name).Key("bytes").Value(written[i].bytes).Key("sha256").Value(written[i].sha256).EndObject();
  j.EndArray().EndObject();
  return j.str();
}

// renameat2 with RENAME_EXCHANGE (glibc 2.28+, Linux 3.15+).
int ExchangePaths(const std::string& a, const std::string& b) {
  if (InjectFault("rename")) return -1;
  return ::renameat2(AT_FDCWD, a.c_str(), AT_FDCWD, b.c_str(), RENAME_EXCHANGE);
}

// Creates the folder that will hold `path`, takes the writer's lock for it
// and removes what killed writers left. Sets *parent and *name.
std::unique_ptr<Lock> PrepareTarget(const std::string& path, std::string* parent, std::string* name) {
  Split(path, parent, name);
  if (name->empty() || *name == "." || *name == "..")
    throw OutputError(path + ": cannot be an output (it names the root or no folder of its own); give a folder "
                      "inside another");
  std::error_code ec;
  if (InjectFault("mkdir")) Fail(*parent + ": cannot create the output folder");
  fs::create_directories(*parent, ec);
  if (ec) throw OutputError(*parent + ": cannot create the output folder: " + ec.message());
  auto lock = std::make_unique<Lock>(*parent, *name, *parent + "/" + *name);
  RemoveStaleTemporaries(*parent, *name);
  return lock;
}

}  // namespace

namespace {

// The target is replaced as a whole: it must be incal's. True when it exists.
bool CheckReplaceable(const std::string& target, const std::vector<std::string>& owned_names) {
  struct stat st {};
  if (::lstat(target.c_str(), &st) != 0) return false;
  if (S_ISLNK(st.st_mode)) throw OutputError(target + ": is a symbolic link; give the real output directory");
  if (!S_ISDIR(st.st_mode)) throw OutputError(target + ": exists and is not a directory");
  std::error_code ec;
  std::vector<std::string> foreign;
  for (const auto& e : fs::directory_iterator(target, ec)) {
    const std::string f = e.path().filename().string();
    if (f != kManifestName && std::find(owned_names.begin(), owned_names.end(), f) == owned_names.end())
      foreign.push_back(f);
  }
  if (ec) throw OutputError(target + ": cannot list the output directory: " + ec.message());
  if (!foreign.empty()) {
    std::string list;
    for (size_t i = 0; i < foreign.size() && i < 5; ++i) list += (i ? ", " : "") + foreign[i];
    throw OutputError(target + ": holds files incal did not write (" + list + (foreign.size() > 5 ? ", ..." : "") +
                      "); incal replaces its output directory as a whole, so give an empty or incal-only one");
  }
  return true;
}

// The files and then the manifest into the new directory `temp` (named
// for `target` in messages); the manifest's SHA-256.
std::string WriteFilesInto(const std::string& temp, const std::string& target, const std::vector<OutputFile>& files,
                           Durability durability) {
  const int dfd = ::open(temp.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd < 0) Fail(temp + ": cannot open");
  std::vector<Written> written;
  std::string manifest_sha256;
  try {
    for (const auto& f : files) written.push_back(CreateFile(dfd, f, target + "/" + f.name, durability));
    written.push_back(CreateFile(dfd, OutputFile(kManifestName, ManifestJson(files, written)),
                                 target + "/" + kManifestName, durability));  // last
    manifest_sha256 = written.back().sha256;
    SyncAndClose(&written);
    if (durability == Durability::kSyncEach && (InjectFault("fsync") || ::fsync(dfd) != 0))
      Fail(temp + ": cannot sync the new directory");
  } catch (...) {
    CloseAll(&written);
    ::close(dfd);
    throw;
  }
  ::close(dfd);
  return manifest_sha256;
}

}  // namespace

std::string WriteOutputSet(const std::string& dir, const std::vector<OutputFile>& files,
                           const std::vector<std::string>& owned_names, Durability durability) {
  std::string parent, name;
  const auto lock = PrepareTarget(dir, &parent, &name);
  const std::string target = parent + "/" + name;
  const bool exists = CheckReplaceable(target, owned_names);
  std::error_code ec;
  std::string temp = parent + "/." + name + ".incal-new-XXXXXX";
  if (InjectFault("mkdir") || ::mkdtemp(&temp[0]) == nullptr) Fail(parent + ": cannot create a temporary directory");
  std::string manifest_sha256;
  try {
    manifest_sha256 = WriteFilesInto(temp, target, files, durability);
    if (::chmod(temp.c_str(), 0755) != 0) Fail(temp + ": cannot set permissions");
    if (exists) {
      if (ExchangePaths(temp, target) != 0) Fail(target + ": cannot put the new outputs in place");
    } else if (InjectFault("rename") || ::rename(temp.c_str(), target.c_str()) != 0) {
      Fail(target + ": cannot put the new outputs in place");
    }
  } catch (...) {
    fs::remove_all(temp, ec);
    throw;
  }
  lock->Kept();
  // `temp` now holds the previous set, or nothing.
  const std::string old = parent + "/." + name + ".incal-old-" + RandomSuffix();
  if (exists && ::rename(temp.c_str(), old.c_str()) == 0) fs::remove_all(old, ec);
  if (durability == Durability::kSyncEach) SyncDirectory(parent);
  return manifest_sha256;
}

struct AtomicFileWriter::State {
  std::unique_ptr<Lock> lock;
  std::string path, parent, name, temp;
  int dirfd = -1, fd = -1;
  Durability durability = Durability::kSyncEach;
  bool committed = false;
};

AtomicFileWriter::AtomicFileWriter(const std::string& path, Durability durability) : s_(std::make_unique<State>()) {
  State& s = *s_;
  s.path = path;
  s.durability = durability;
  s.lock = PrepareTarget(path, &s.parent, &s.name);
  s.dirfd = ::open(s.parent.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (s.dirfd < 0) Fail(s.parent + ": cannot open the output folder");
  s.temp = "." + s.name + ".incal-new-" + RandomSuffix();
  s.fd = InjectFault("open") ? -1
                             : ::openat(s.dirfd, s.temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (s.fd < 0) {
    ::close(s.dirfd);
    s.dirfd = -1;
    Fail(path + ": cannot create");
  }
}

AtomicFileWriter::~AtomicFileWriter() {
  if (!s_) return;
  if (s_->fd >= 0) ::close(s_->fd);
  if (!s_->committed && s_->dirfd >= 0) ::unlinkat(s_->dirfd, s_->temp.c_str(), 0);
  if (s_->dirfd >= 0) ::close(s_->dirfd);
}

void AtomicFileWriter::Write(const std::string& chunk) { WriteAll(s_->fd, chunk, s_->path); }

void AtomicFileWriter::Commit() {
  State& s = *s_;
  if (s.durability == Durability::kSyncEach) Sync(s.fd, s.path);
  const int fd = s.fd;
  s.fd = -1;
  if (::close(fd) != 0) Fail(s.path + ": cannot close");
  if (InjectFault("rename") || ::renameat(s.dirfd, s.temp.c_str(), s.dirfd, s.name.c_str()) != 0)
    Fail(s.path + ": cannot put the new file in place");
  s.committed = true;
  s.lock->Kept();
  const bool failed = s.durability == Durability::kSyncEach && (InjectFault("fsync") || ::fsync(s.dirfd) != 0);
  if (failed) Fail(s.parent + ": cannot sync the directory to disk");
}

void WriteFileAtomically(const std::string& path, const std::string& content, Durability durability) {
  AtomicFileWriter w(path, durability);
  w.Write(content);
  w.Commit();
}

void EnsureWritableFolder(const std::string& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw OutputError(dir + ": the output folder is a file (or something else); give a folder");
  if (InjectFault("mkdir")) Fail(dir + ": cannot create the output folder");
  fs::create_directories(dir, ec);
  if (ec) throw OutputError(dir + ": cannot create the output folder: " + ec.message());
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw OutputError(dir + ": cannot write into the output folder: " + std::strerror(errno));
}

void RemoveFileIfPresent(const std::string& path) {
  std::error_code ec;
  fs::remove(path, ec);
  if (ec && ec != std::errc::no_such_file_or_directory) throw OutputError(path + ": cannot remove it: " + ec.message());
}

bool VerifyOutputSet(const std::string& dir, std::string* why, const std::string& only) {
  const std::string manifest = (fs::path(dir) / kManifestName).string();
  YAML::Node m;  // JSON is YAML
  try {
    m = YamlReader::Parse(ReadInputFile(manifest, kMaxConfigBytes, "the output manifest", true), manifest);
  } catch (const std::exception& e) {
    *why = manifest + ": missing or unreadable, so the set cannot be shown complete (" + e.what() + ")";
    return false;
  }
  try {
    bool listed = only.empty();
    for (const auto& f : m["files"]) {
      const std::string name = f["name"].as<std::string>();
      if (!only.empty() && name != only) continue;
      listed = true;
      const std::string path = (fs::path(dir) / name).string();
      const std::string content = ReadInputFile(path, UINT64_MAX, "an output file", true);
      if (content.size() != f["bytes"].as<size_t>() || Sha256Hex(content) != f["sha256"].as<std::string>()) {
        *why = path + ": does not match " + manifest + " (size or SHA-256): the set is not the one written";
        return false;
      }
    }
    if (!listed) {
      *why = manifest + ": does not list " + only;
      return false;
    }
  } catch (const std::exception& e) {
    *why = dir + ": " + e.what();
    return false;
  }
  return true;
}

}  // namespace incal
