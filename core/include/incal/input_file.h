// Opening input files so that reading is bounded: regular files only (a
// FIFO, a character device or a directory is refused by name before any
// read could block or run without end), no larger than a limit, read
// through one descriptor so the file checked is the file read.
#ifndef INCAL_INPUT_FILE_H_
#define INCAL_INPUT_FILE_H_

#include <cstdint>
#include <string>

namespace incal {

// Limits, documented in docs/formats.md ("Input limits").
constexpr uint64_t kMaxConfigBytes = 16ull << 20;            // configs and coefficients.yaml
constexpr uint64_t kDefaultMaxDatasetBytes = 4096ull << 20;  // dataset.max_mb default

// Reads a whole input file. `what` names it in messages ("the dataset
// file"). DataError (exit 3) for datasets, ConfigError (exit 2) for configs:
// chosen by `config`.
std::string ReadInputFile(const std::string& path, uint64_t max_bytes, const std::string& what, bool config);

// A line-by-line reader over a checked input file: the same checks, and the
// byte limit enforced while reading (a file that grows is stopped too).
class InputLines {
 public:
  InputLines(const std::string& path, uint64_t max_bytes, const std::string& what);
  ~InputLines();
  InputLines(const InputLines&) = delete;
  InputLines& operator=(const InputLines&) = delete;
  // The next line without its end of line; false at the end of the file.
  bool Next(std::string* line);

 private:
  bool Fill();
  std::string path_, what_;
  uint64_t max_bytes_, total_ = 0;
  int fd_ = -1;
  std::string buffer_;
  size_t pos_ = 0;
  bool eof_ = false;
};

}  // namespace incal

#endif  // INCAL_INPUT_FILE_H_
