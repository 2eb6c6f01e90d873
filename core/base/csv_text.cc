#include "base/csv_text.h"

#include <deque>
#include <string_view>

#include "base/errors.h"
#include "base/utf8.h"

namespace incal {


std::string CsvText(const std::string& raw) {
  const std::string s = ToValidUtf8(raw);
  const bool quote = s.find_first_of(",\"\r\n") != std::string::npos ||
                     (!s.empty() && (s.front() == ' ' || s.back() == ' ' || s.front() == '#'));
  if (!quote) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

namespace {

// One line's fields, RFC 4180 style: a field may be quoted ("..."), with a
// doubled quote standing for one; quotes are removed and commas inside them
// kept. Spaces around a field are trimmed. A line break inside quotes (a
// field spanning lines) is not supported and is refused, as is a NUL byte
// or text that is not UTF-8. Unquoted fields are views into the line,
// quoted ones into *quoted (a deque: its strings stay put as it grows), and
// the message naming the place is built only on an error: this runs per row.
template <class Where>
void Split(std::string_view line, const Where& where, std::vector<std::string_view>* out,
           std::deque<std::string>* quoted) {
  if (line.find('\0') != std::string_view::npos)
    throw DataError(where() + ", byte " + std::to_string(line.find('\0') + 1) + ": a NUL byte; this is not a text CSV");
  const size_t bad = InvalidUtf8Offset(line);
  if (bad != std::string_view::npos)
    throw DataError(where() + ", byte " + std::to_string(bad + 1) + ": not valid UTF-8 text");
  out->clear();
  size_t i = 0, used = 0;
  for (;;) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    if (i < line.size() && line[i] == '"') {
      const size_t column = out->size() + 1;
      if (quoted->size() <= used) quoted->emplace_back();
      std::string& field = (*quoted)[used++];
      field.clear();
      for (++i;; ++i) {
        if (i >= line.size())
          throw DataError(where() + ": field " + std::to_string(column) +
                          ": a quoted field is not closed on this line (fields spanning lines are not supported)");
        if (line[i] == '"') {
          if (i + 1 < line.size() && line[i + 1] == '"') {
            field += '"';
            ++i;
            continue;
          }
          ++i;
          break;
        }
        field += line[i];
      }
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
      if (i < line.size() && line[i] != ',')
        throw DataError(where() + ": field " + std::to_string(column) + ": text after the closing quote");
      out->emplace_back(field);
    } else {
      size_t end = line.find(',', i);
      if (end == std::string_view::npos) end = line.size();
      size_t last = end;
      while (last > i && (line[last - 1] == ' ' || line[last - 1] == '\t' || line[last - 1] == '\r')) --last;
      const std::string_view field(line.data() + i, last - i);
      if (field.find('"') != std::string_view::npos)
        throw DataError(where() + ": field " + std::to_string(out->size() + 1) +
                        ": a quote inside an unquoted field; quote the whole field (\"...\") and double inner quotes");
      out->push_back(field);
      i = end;
    }
    if (i >= line.size()) break;
    ++i;  // the comma
  }
}

}  // namespace

void SplitCsvFields(std::string_view line, const std::string& file, size_t line_no,
                    std::vector<std::string_view>* out, std::deque<std::string>* quoted) {
  Split(line, [&] { return file + ":" + std::to_string(line_no); }, out, quoted);
}

std::vector<std::string> SplitCsvFields(const std::string& line, const std::string& where) {
  std::vector<std::string_view> views;
  std::deque<std::string> quoted;
  Split(line, [&] { return where; }, &views, &quoted);
  return std::vector<std::string>(views.begin(), views.end());
}

bool IsSkippedCsvLine(const std::string& line) {
  const size_t a = line.find_first_not_of(" \t\r");
  return a == std::string::npos || line[a] == '#';
}

void RefuseCrLineEndings(const std::string& line, const std::string& where) {
  const size_t cr = line.find('\r');
  if (cr == std::string::npos || cr + 1 == line.size()) return;  // none, or the CR of CR LF
  throw DataError(where + ": the lines end with CR alone (classic Mac OS line endings); incal reads LF or CR LF "
                  "line endings: convert the file, e.g. tr '\\r' '\\n' < old.csv > new.csv");
}

}  // namespace incal
