// Writing outputs so that a reader never sees a mix (docs/reliability.md).
//
// An output *set* (a fit's coefficients.yaml, report.json, stations.csv) is
// the whole content of its directory. It is written into a fresh private
// directory beside the target (mkdtemp), every file created with O_EXCL |
// O_NOFOLLOW and fsynced, then a manifest with each file's size and SHA-256
// last, then the directory is fsynced and atomically exchanged with the
// target (renameat2 RENAME_EXCHANGE; a plain rename when there is none yet),
// and the parent fsynced. At every instant the target path holds the
// previous complete set or the new complete set. A lock file beside the
// target (flock) makes a second concurrent writer fail at once with a clear
// message. Temporaries of killed runs are removed by the next writer, which
// holds the lock. Every failed system call is an OutputError (exit 6) that
// names the file; the previous set is then untouched.
#ifndef INCAL_OUTPUT_SET_H_
#define INCAL_OUTPUT_SET_H_

#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace incal {

constexpr const char* kManifestName = "incal-manifest.json";

// kSyncEach: every file and directory is fsynced before and after the
// swap, so the new set is on disk when the call returns. kDeferred skips the
// fsyncs (a batch syncs once at the end, DeferredSync): after a power
// failure a set may then be torn, which VerifyOutputSet detects; kills and
// I/O errors behave as with kSyncEach.
enum class Durability { kSyncEach, kDeferred };

struct OutputFile {
  using Producer = std::function<void(const std::function<void(const std::string&)>&)>;
  OutputFile(std::string file_name, std::string text) : name(std::move(file_name)), content(std::move(text)) {}
  OutputFile(std::string file_name, Producer producer) : name(std::move(file_name)), produce(std::move(producer)) {}

  std::string name;  // a plain file name inside the set's directory
  std::string content;
  // When set, the content comes from here instead, piece by piece: it is
  // written and hashed as it comes and never held whole (stations.csv of a
  // million stations). produce(write) calls write(piece) for each piece.
  Producer produce;
};

// Replaces directory `dir` with exactly `files` (plus the manifest). An
// existing `dir` must hold nothing but names incal writes there
// (`owned_names` and the manifest); anything else is refused, since the
// directory is replaced as a whole. Returns the SHA-256 (hex) of the
// manifest written, which identifies the set.
std::string WriteOutputSet(const std::string& dir, const std::vector<OutputFile>& files,
                           const std::vector<std::string>& owned_names, Durability durability = Durability::kSyncEach);

// One file, atomically: a private temporary in the same directory, fsynced,
// renamed over `path`, the directory fsynced. Locked like a set.
void WriteFileAtomically(const std::string& path, const std::string& content,
                         Durability durability = Durability::kSyncEach);
// One file written in pieces (a stream too large to hold) and put in place
// atomically by Commit, as WriteFileAtomically does. Destroyed without
// Commit (an error, an exception), it leaves the previous file and no
// temporary behind.
class AtomicFileWriter {
 public:
  explicit AtomicFileWriter(const std::string& path, Durability durability = Durability::kSyncEach);
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;
  void Write(const std::string& chunk);
  void Commit();

 private:
  struct State;
  std::unique_ptr<State> s_;
};

// Creates folder `dir` (and its parents) if it is not there and checks that
// this process may create files in it: an OutputError naming it otherwise
// (a file in its place, a read-only folder or file system, no permission).
void EnsureWritableFolder(const std::string& dir);
// Removes file `path` if it is there; an OutputError naming it when that fails.
void RemoveFileIfPresent(const std::string& path);

// Whether `dir` holds a complete set: its manifest is present and every
// file it lists (or only the file `only`, which it must list) has the
// listed size and SHA-256. `why` says what is wrong.
bool VerifyOutputSet(const std::string& dir, std::string* why, const std::string& only = "");

}  // namespace incal

#endif  // INCAL_OUTPUT_SET_H_
