// A calibration dataset: raw triad readings per station, and where present
// the stand angles, temperatures and times (docs/formats.md, "Dataset").
#ifndef INCAL_DATASET_H_
#define INCAL_DATASET_H_

#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "geometry/axes.h"
#include "geometry/geometry.h"

namespace incal {

struct Dataset {
  std::string path;                 // where it was read from, for messages
  std::vector<std::string> station;  // station ids
  std::vector<uint32_t> line;        // source line of each station (4 bytes: a fit holds one per station)
  // Given as arrays (Python), not read from a file: `path` names the source
  // ("the DataFrame") and `line` holds each station's 0-based row.
  bool in_memory = false;
  bool has_gravity = false, has_magnetic = false, has_angles = false, has_temp = false,
       has_time = false, has_rate = false;
  std::vector<double> raw_g, raw_b;  // 3 per station, tool axes (after the axis map)
  std::vector<double> raw_w;         // rate gyro (wx wy wz), likewise; empty without
  std::vector<StandAngles> angles;
  std::vector<double> temp, time;
  // `# key: value` comment lines before the header (e.g. `# serial: MWD-0412`).
  std::map<std::string, std::string> metadata;
  // Further columns read as text when a job asks for them (DatasetSpec::
  // text_columns), e.g. compare's leave-group-out `run` column.
  std::map<std::string, std::vector<std::string>> text;

  size_t size() const { return station.size(); }
  // Station s's place for messages: "file:line", or "the DataFrame: row 7".
  std::string Where(size_t s) const {
    return path + (in_memory ? ": row " : ":") + std::to_string(line[s]);
  }
};

// Which columns a job needs; a missing required column is a DataError.
struct DatasetRequirements {
  bool gravity = false, magnetic = false, angles = false, temp = false, rate = false;
};

struct DatasetSpec {
  std::string path;                            // absolute or relative to the working directory
  std::map<std::string, std::string> columns;  // incal name -> name in the file
  AxisMap axes;
  uint64_t max_bytes = 4096ull << 20;  // dataset.max_mb; larger files are refused
  std::vector<std::string> text_columns;  // required extra columns, kept as text
  // dataset.rates: the rate gyro in a file of its own, joined row by row on
  // its time column (equal times required); empty path: none.
  std::string rates_path;
  std::map<std::string, std::string> rates_columns;
};

// Reads a dataset CSV. Errors name the file, line and column. With
// threads > 1 the rows are parsed on that many threads, blocks of lines read
// in order (the same dataset, and the same first error, as with one).
Dataset ReadDataset(const DatasetSpec& spec, const DatasetRequirements& need, int threads = 1);

class LineSource;
// A dataset read a block of rows at a time (apply streams large files):
// the constructor reads up to the header and checks the columns.
class DatasetReader {
 public:
  DatasetReader(LineSource& in, const DatasetSpec& spec, const DatasetRequirements& need);
  // The dataset's path, flags, metadata and text columns, without rows.
  const Dataset& Header() const { return header_data_; }
  // Appends up to max_rows rows to *d (made from Header()); the number read,
  // 0 at the end. Station ids default to the row number over the whole file.
  size_t ReadRows(Dataset* d, size_t max_rows);
  // Every remaining row, parsed on `threads` threads.
  void ReadAllRows(Dataset* d, int threads);

  // One row's fields (views into the line and `quoted`), reused row to row.
  struct RowScratch {
    std::vector<std::string_view> fields;
    std::deque<std::string> quoted;
  };

 private:
  // Appends data row `text` (file line line_no, row_no-th row) to *d.
  void ParseRow(std::string_view text, size_t line_no, size_t row_no, Dataset* d, RowScratch* scratch) const;
  double Number(const RowScratch& row, long col, size_t line_no) const;
  // Reads to the header row (into header_), returning the "# key: value"
  // metadata lines above it.
  std::map<std::string, std::string> ReadHeader();
  // ReadAllRows' three stages: a block of lines read (false at the end),
  // parsed, appended to *d in order; *expected_rows estimated from the
  // first block and the file's size before reading (file_bytes, 0: unknown).
  struct RowBlock;
  bool ReadBlock(RowBlock* b, uint64_t file_bytes, bool* done, size_t* expected_rows);
  void ParseBlock(RowBlock* b) const;
  static void AppendBlock(RowBlock* b, size_t expected_rows, Dataset* d);
  // The caller's; they outlive the reader, which lives for one read.
  LineSource& in_;
  const DatasetSpec& spec_;
  std::vector<std::string> header_;
  RowScratch scratch_;
  Dataset header_data_;
  std::vector<long> cg_, cb_, cw_, ca_, ct_, ctime_;
  long station_col_ = -1;
  std::vector<std::pair<std::string, long>> text_cols_;
  size_t line_no_ = 0, rows_read_ = 0;
};
// The same from lines already open (spec.path names them in messages).
Dataset ParseDataset(LineSource& lines, const DatasetSpec& spec, const DatasetRequirements& need, int threads = 1);

}  // namespace incal

#endif  // INCAL_DATASET_H_
