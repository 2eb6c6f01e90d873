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

// Lines of text, one at a time, without their end of line.
class LineSource {
 public:
  virtual ~LineSource() = default;
  // The next line; false at the end.
  virtual bool Next(std::string* line) = 0;
  // The size in bytes of the whole input when known (0: not known), for
  // sizing what is read from it; never a limit.
  virtual uint64_t SizeHint() const { return 0; }
};

// The lines of a text in memory (parsers' tests and fuzzing).
class TextLines : public LineSource {
 public:
  explicit TextLines(const std::string& text) : text_(text) {}
  bool Next(std::string* line) override;

 private:
  const std::string& text_;  // the caller's; it outlives the source
  size_t pos_ = 0;
};

// A line-by-line reader over a checked input file: the same checks, and the
// byte limit enforced while reading (a file that grows is stopped too).
class InputLines : public LineSource {
 public:
  InputLines(const std::string& path, uint64_t max_bytes, const std::string& what);
  ~InputLines() override;
  InputLines(const InputLines&) = delete;
  InputLines& operator=(const InputLines&) = delete;
  bool Next(std::string* line) override;
  uint64_t SizeHint() const override;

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
