// Writes a set of output files so that none appears until all are complete:
// each is written to a temporary name in its final folder, then all are
// renamed. A failure (or a crash) before Commit leaves no file under a final
// name, only hidden temporaries that Commit's caller removes on error.
#ifndef INCAL_ATOMIC_OUTPUT_H_
#define INCAL_ATOMIC_OUTPUT_H_

#include <string>
#include <vector>

namespace incal {

class AtomicOutputSet {
 public:
  ~AtomicOutputSet();  // removes temporaries not committed
  void Add(const std::string& path, const std::string& content);
  // Creates folders as needed, writes, fsyncs and renames. Throws Error
  // (exit code 2 usage, as for a bad output path) naming the file on failure.
  void Commit();

 private:
  struct Entry {
    std::string path, temp, content;
  };
  std::vector<Entry> entries_;
  bool committed_ = false;
};

}  // namespace incal

#endif  // INCAL_ATOMIC_OUTPUT_H_
