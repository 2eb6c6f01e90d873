#include "data/dataset.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <exception>
#include <iterator>
#include <new>
#include <set>
#include <stdexcept>

#include "base/csv_text.h"
#include "base/errors.h"
#include "base/ordered_blocks.h"
#include "base/utf8.h"
#include "io/input_file.h"

namespace incal {
namespace {

std::string Trim(const std::string& s) {
  size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  size_t b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

// A decimal number as a dataset holds it: an optional sign, digits with a
// '.', an optional exponent. Hexadecimal floats, "inf" and "nan" are
// refused. Returns false when the whole text is not such a number.
bool ParseDecimal(std::string_view s, double* v) {
  const char* first = s.data();
  const char* last = s.data() + s.size();
  if (first != last && *first == '+') ++first;
  if (first == last) return false;
  const auto r = std::from_chars(first, last, *v, std::chars_format::general);
  // A finite number taking the whole text: from_chars reads only digits,
  // '.', signs and exponents then (the per-field path of large files).
  if (r.ec == std::errc() && r.ptr == last && std::isfinite(*v)) return true;
  for (const char* p = first; p != last; ++p)
    if (!(std::isdigit(static_cast<unsigned char>(*p)) || *p == '.' || *p == 'e' || *p == 'E' || *p == '-' ||
          *p == '+'))
      return false;
  return r.ec == std::errc() && r.ptr == last;
}

}  // namespace

namespace {

// dataset.rates joined onto d: the same number of rows at the same times.
void JoinRates(const DatasetSpec& spec, int threads, Dataset* d) {
  DatasetSpec rs;
  rs.path = spec.rates_path;
  rs.columns = spec.rates_columns;
  rs.axes = spec.axes;
  rs.max_bytes = spec.max_bytes;
  DatasetRequirements need;
  need.rate = true;
  InputLines in(rs.path, rs.max_bytes, "the rates file (dataset.rates.path)");
  Dataset w = ParseDataset(in, rs, need, threads);
  if (d->has_rate)
    throw DataError(spec.path + ": has rate columns (wx, wy, wz) and dataset.rates names another file; give one");
  if (!d->has_time || !w.has_time)
    throw DataError((d->has_time ? w.path : d->path) +
                    ": no time column 't'; dataset.rates joins its rows to dataset.path's by time");
  if (w.size() != d->size())
    throw DataError(w.path + ": " + std::to_string(w.size()) + " rows, but " + d->path + " has " +
                    std::to_string(d->size()) + "; dataset.rates must give a rate for every row, at the same times");
  for (size_t i = 0; i < w.size(); ++i)
    if (!(std::fabs(w.time[i] - d->time[i]) <= 1e-9 * std::max(1.0, std::fabs(d->time[i]))))
      throw DataError(w.Where(i) + ": time " + std::to_string(w.time[i]) + " s, but " + d->Where(i) + " has " +
                      std::to_string(d->time[i]) + " s; dataset.rates' rows must be at dataset.path's times");
  d->has_rate = true;
  d->raw_w = std::move(w.raw_w);
}

}  // namespace

Dataset ReadDataset(const DatasetSpec& spec, const DatasetRequirements& need, int threads) {
  InputLines in(spec.path, spec.max_bytes, "the dataset file");
  if (spec.rates_path.empty()) return ParseDataset(in, spec, need, threads);
  DatasetRequirements main_need = need;
  main_need.rate = false;
  Dataset d = ParseDataset(in, spec, main_need, threads);
  JoinRates(spec, threads, &d);
  return d;
}

namespace {

// The header's columns by name, with dataset.columns' renames.
class ColumnIndex {
 public:
  ColumnIndex(const std::vector<std::string>& header, const DatasetSpec& spec, size_t header_line)
      : spec_(spec), where_(spec.path + ":" + std::to_string(header_line)) {
    for (size_t i = 0; i < header.size(); ++i) {
      if (header[i].empty())
        throw DataError(where_ + ": column " + std::to_string(i + 1) + " has an empty name");
      if (!index_.emplace(header[i], i).second)
        throw DataError(where_ + ": duplicated column name '" + header[i] + "'");
    }
  }
  std::string FileName(const std::string& name) const {
    auto it = spec_.columns.find(name);
    return it == spec_.columns.end() ? name : it->second;
  }
  long Find(const std::string& name) const {
    auto it = index_.find(FileName(name));
    return it == index_.end() ? -1 : static_cast<long>(it->second);
  }
  // The group's columns into *cols; false when the group is absent and not
  // required, an error naming the missing ones when it is partial or required.
  bool FindGroup(const std::vector<std::string>& names, bool required, const std::string& what,
                 std::vector<long>* cols) const {
    std::vector<std::string> missing;
    for (const auto& n : names) {
      cols->push_back(Find(n));
      if (cols->back() < 0) missing.push_back(FileName(n));
    }
    if (missing.size() == names.size() && !required) return false;
    if (!missing.empty()) {
      std::string list;
      for (const auto& m : missing) list += (list.empty() ? "'" : ", '") + m + "'";
      throw DataError(where_ + ": missing column " + list + " (" + what + ")" +
                      (spec_.columns.empty() ? "" : "; check dataset.columns"));
    }
    return true;
  }
  // A text column, by its own name (dataset.columns does not rename these).
  long FindText(const std::string& name) const {
    auto it = index_.find(name);
    if (it == index_.end()) throw DataError(where_ + ": missing column '" + name + "'");
    return static_cast<long>(it->second);
  }

 private:
  const DatasetSpec& spec_;  // the reader's, which outlives the index
  std::string where_;        // file:line of the header
  std::map<std::string, size_t> index_;
};

}  // namespace

std::map<std::string, std::string> DatasetReader::ReadHeader() {
  const std::string& file = spec_.path;
  std::string text;
  std::map<std::string, std::string> metadata;
  while (in_.Next(&text)) {
    ++line_no_;
    if (line_no_ == 1 && text.size() >= 3 && text.compare(0, 3, "\xEF\xBB\xBF") == 0) text = text.substr(3);
    const std::string t = Trim(text);
    const size_t colon = t.find(':');
    if (!t.empty() && t[0] == '#' && colon != std::string::npos) {
      const std::string key = Trim(t.substr(1, colon - 1));
      if (!key.empty() && key.find_first_of(" \t,") == std::string::npos) metadata[key] = Trim(t.substr(colon + 1));
    }
    RefuseCrLineEndings(text, file + ":" + std::to_string(line_no_));
    if (IsSkippedCsvLine(text)) continue;
    header_ = SplitCsvFields(text, file + ":" + std::to_string(line_no_));
    break;
  }
  if (header_.empty()) throw DataError(file + ": the file is empty; expected a header row and data rows");
  return metadata;
}

DatasetReader::DatasetReader(LineSource& in, const DatasetSpec& spec, const DatasetRequirements& need)
    : in_(in), spec_(spec) {
  std::map<std::string, std::string> metadata = ReadHeader();
  const ColumnIndex columns(header_, spec, line_no_);
  Dataset& d = header_data_;
  d.path = spec.path;
  d.metadata = std::move(metadata);
  d.has_gravity = columns.FindGroup({"gx", "gy", "gz"}, need.gravity, "raw accelerometer readings", &cg_);
  d.has_magnetic = columns.FindGroup({"bx", "by", "bz"}, need.magnetic, "raw magnetometer readings", &cb_);
  d.has_rate = columns.FindGroup({"wx", "wy", "wz"}, need.rate, "raw rate-gyro readings", &cw_);
  d.has_angles = columns.FindGroup({"inc", "tf", "azi"}, need.angles, "stand angles in degrees", &ca_);
  d.has_temp = columns.FindGroup({"temp"}, need.temp, "temperature in degrees C", &ct_);
  d.has_time = columns.FindGroup({"t"}, false, "time in seconds", &ctime_);
  station_col_ = columns.Find("station");
  for (const auto& name : spec.text_columns) {
    const long col = columns.FindText(name);
    d.text[name];
    text_cols_.emplace_back(name, col);
  }
}

double DatasetReader::Number(const RowScratch& row, long col, size_t line_no) const {
  double v = 0;
  if (ParseDecimal(row.fields[col], &v) && std::isfinite(v)) return v;  // the common case: no message built
  const std::string s(row.fields[col]);
  const std::string where = spec_.path + ":" + std::to_string(line_no) + ": column '" + header_[col] + "'";
  if (s.empty()) throw DataError(where + ": empty field; expected a number");
  if (!ParseDecimal(s, &v)) {
    std::string lower;
    for (char ch : s) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    if (lower.find("nan") != std::string::npos || lower.find("inf") != std::string::npos)
      throw DataError(where + ": '" + s + "' is not a finite number");
    throw DataError(where + ": '" + s + "' is not a number" +
                    (lower.find("0x") != std::string::npos ? " (hexadecimal floats are not accepted)"
                                                           : " (expected a decimal number such as -1.25e3)"));
  }
  throw DataError(where + ": '" + s + "' is out of the range of a double");
}

void DatasetReader::ParseRow(std::string_view text, size_t line_no, size_t row_no, Dataset* d,
                             RowScratch* row) const {
  const std::string& file = spec_.path;
  SplitCsvFields(text, file, line_no, &row->fields, &row->quoted);
  const std::vector<std::string_view>& f = row->fields;
  if (f.size() != header_.size())
    throw DataError(file + ":" + std::to_string(line_no) + ": " + std::to_string(f.size()) + " fields; expected " +
                    std::to_string(header_.size()) + " as in the header");
  if (line_no > UINT32_MAX)
    throw DataError(file + ": more than " + std::to_string(UINT32_MAX) + " lines; split the file");
  d->line.push_back(static_cast<uint32_t>(line_no));
  d->station.push_back(station_col_ >= 0 ? std::string(f[station_col_]) : std::to_string(row_no));
  double raw[3], tool[3];
  if (d->has_gravity) {
    for (int i = 0; i < 3; ++i) raw[i] = Number(*row, cg_[i], line_no);
    spec_.axes.Apply(raw, tool);
    d->raw_g.insert(d->raw_g.end(), tool, tool + 3);
  }
  if (d->has_magnetic) {
    for (int i = 0; i < 3; ++i) raw[i] = Number(*row, cb_[i], line_no);
    spec_.axes.Apply(raw, tool);
    d->raw_b.insert(d->raw_b.end(), tool, tool + 3);
  }
  if (d->has_rate) {
    for (int i = 0; i < 3; ++i) {
      if (f[cw_[i]].empty())
        throw DataError(file + ":" + std::to_string(line_no) + ": column '" + header_[cw_[i]] +
                        "': empty field; the rate columns must hold a number on every row (a rate series with "
                        "gaps cannot be integrated, and a stand position needs its rate)");
      raw[i] = Number(*row, cw_[i], line_no);
    }
    spec_.axes.Apply(raw, tool);
    d->raw_w.insert(d->raw_w.end(), tool, tool + 3);
  }
  if (d->has_angles)
    d->angles.push_back({Number(*row, ca_[0], line_no), Number(*row, ca_[1], line_no), Number(*row, ca_[2], line_no)});
  if (d->has_temp) d->temp.push_back(Number(*row, ct_[0], line_no));
  if (d->has_time) d->time.push_back(Number(*row, ctime_[0], line_no));
  for (const auto& tc : text_cols_) d->text[tc.first].emplace_back(f[tc.second]);
}

size_t DatasetReader::ReadRows(Dataset* d, size_t max_rows) {
  std::string text;
  size_t rows = 0;
  while (rows < max_rows && in_.Next(&text)) {
    ++line_no_;
    if (IsSkippedCsvLine(text)) continue;
    ++rows_read_;
    ++rows;
    ParseRow(text, line_no_, rows_read_, d, &scratch_);
  }
  return rows;
}

// Blocks of lines read in order (cheap: find the line ends, copy), parsed
// on the workers (the costly part), appended in order. An error, from
// reading or parsing, travels with its block and is thrown when the block
// is reached, so the first error in the file is the one reported.
struct DatasetReader::RowBlock {
  std::string text;                 // the block's data lines, back to back
  std::vector<size_t> ends, lines;  // end offset in text and file line of each
  size_t first_row = 0;
  Dataset rows;
  RowScratch scratch;
  std::exception_ptr error;
};

bool DatasetReader::ReadBlock(RowBlock* b, uint64_t file_bytes, bool* done, size_t* expected_rows) {
  constexpr size_t kLines = 4096;
  if (*done) return false;
  b->text.clear(), b->ends.clear(), b->lines.clear(), b->error = nullptr;
  b->first_row = rows_read_;
  std::string line;
  try {
    while (b->ends.size() < kLines && in_.Next(&line)) {
      ++line_no_;
      if (IsSkippedCsvLine(line)) continue;
      ++rows_read_;
      b->text += line;
      b->ends.push_back(b->text.size());
      b->lines.push_back(line_no_);
    }
  } catch (...) {
    b->error = std::current_exception();
    *done = true;
    return true;
  }
  if (b->ends.empty()) *done = true;
  // The rows the file will give, from the first block's bytes per row: the
  // dataset is sized once instead of growing (and being copied) by doubling.
  if (b->first_row == 0 && !b->ends.empty() && file_bytes > 0)
    *expected_rows = static_cast<size_t>(std::min<uint64_t>(
        file_bytes / std::max<size_t>(1, (b->text.size() + b->ends.size()) / b->ends.size()) * 21 / 20,
        uint64_t(1) << 32));
  return !b->ends.empty();
}

void DatasetReader::ParseBlock(RowBlock* b) const {
  b->rows = header_data_;
  Dataset& r = b->rows;
  const size_t n = b->ends.size();
  r.line.reserve(n), r.station.reserve(n), r.angles.reserve(r.has_angles ? n : 0);
  r.raw_g.reserve(r.has_gravity ? 3 * n : 0), r.raw_b.reserve(r.has_magnetic ? 3 * n : 0);
  r.raw_w.reserve(r.has_rate ? 3 * n : 0);
  try {
    for (size_t i = 0, start = 0; i < n; start = b->ends[i++]) {
      if (b->error) break;
      ParseRow(std::string_view(b->text).substr(start, b->ends[i] - start), b->lines[i], b->first_row + i + 1, &r,
               &b->scratch);
    }
  } catch (...) {
    if (!b->error) b->error = std::current_exception();
  }
}

void DatasetReader::AppendBlock(RowBlock* b, size_t expected_rows, Dataset* d) {
  if (b->error) std::rethrow_exception(b->error);
  const Dataset& r = b->rows;
  if (b->first_row == 0 && expected_rows > r.line.size()) {
    // Only a hint: capacity never touched is never resident, and a file
    // whose first rows are far shorter than the rest (an estimate too large
    // to reserve) just grows as before.
    const size_t n = expected_rows;
    try {
      d->line.reserve(n), d->station.reserve(n), d->angles.reserve(r.angles.empty() ? 0 : n);
      d->raw_g.reserve(r.raw_g.empty() ? 0 : 3 * n), d->raw_b.reserve(r.raw_b.empty() ? 0 : 3 * n);
      d->raw_w.reserve(r.raw_w.empty() ? 0 : 3 * n);
      d->temp.reserve(r.temp.empty() ? 0 : n), d->time.reserve(r.time.empty() ? 0 : n);
    } catch (const std::bad_alloc&) {
    } catch (const std::length_error&) {
    }
  }
  d->line.insert(d->line.end(), r.line.begin(), r.line.end());
  d->station.insert(d->station.end(), std::make_move_iterator(b->rows.station.begin()),
                    std::make_move_iterator(b->rows.station.end()));
  d->raw_g.insert(d->raw_g.end(), r.raw_g.begin(), r.raw_g.end());
  d->raw_b.insert(d->raw_b.end(), r.raw_b.begin(), r.raw_b.end());
  d->raw_w.insert(d->raw_w.end(), r.raw_w.begin(), r.raw_w.end());
  d->angles.insert(d->angles.end(), r.angles.begin(), r.angles.end());
  d->temp.insert(d->temp.end(), r.temp.begin(), r.temp.end());
  d->time.insert(d->time.end(), r.time.begin(), r.time.end());
  for (auto& tc : b->rows.text) {
    auto& to = d->text[tc.first];
    to.insert(to.end(), std::make_move_iterator(tc.second.begin()), std::make_move_iterator(tc.second.end()));
  }
}

void DatasetReader::ReadAllRows(Dataset* d, int threads) {
  if (threads <= 1) {
    ReadRows(d, static_cast<size_t>(-1));
    return;
  }
  bool done = false;
  size_t expected_rows = 0;
  const uint64_t file_bytes = in_.SizeHint();
  OrderedPipeline<RowBlock>(
      threads, 2, [&](RowBlock* b) { return ReadBlock(b, file_bytes, &done, &expected_rows); },
      [&](RowBlock* b) { ParseBlock(b); }, [&](RowBlock* b) { AppendBlock(b, expected_rows, d); });
}

Dataset ParseDataset(LineSource& in, const DatasetSpec& spec, const DatasetRequirements& need, int threads) {
  DatasetReader reader(in, spec, need);
  Dataset d = reader.Header();
  reader.ReadAllRows(&d, threads);
  if (d.size() == 0) throw DataError(spec.path + ": no data rows after the header");
  // Growth by doubling leaves up to half of each vector unused for the whole
  // fit; one copy now returns it (a fit's peak memory comes later).
  for (auto* v : {&d.raw_g, &d.raw_b, &d.raw_w, &d.temp, &d.time}) v->shrink_to_fit();
  d.angles.shrink_to_fit();
  d.line.shrink_to_fit();
  d.station.shrink_to_fit();
  return d;
}

}  // namespace incal
