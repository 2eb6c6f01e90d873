#include "incal/csv_text.h"

#include "incal/errors.h"
#include "incal/utf8.h"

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
// or text that is not UTF-8. The field strings of *out are reused, and the
// message naming the place is built only on an error: this runs per row.
template <class Where>
void Split(const std::string& line, const Where& where, std::vector<std::string>* out) {
  if (line.find('\0') != std::string::npos)
    throw DataError(where() + ", byte " + std::to_string(line.find('\0') + 1) + ": a NUL byte; this is not a text CSV");
  const size_t bad = InvalidUtf8Offset(line);
  if (bad != std::string::npos)
    throw DataError(where() + ", byte " + std::to_string(bad + 1) + ": not valid UTF-8 text");
  size_t count = 0, i = 0;
  for (;;) {
    if (out->size() <= count) out->emplace_back();
    std::string& field = (*out)[count];
    field.clear();
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    if (i < line.size() && line[i] == '"') {
      const size_t column = count + 1;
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
    } else {
      size_t end = line.find(',', i);
      if (end == std::string::npos) end = line.size();
      size_t last = end;
      while (last > i && (line[last - 1] == ' ' || line[last - 1] == '\t' || line[last - 1] == '\r')) --last;
      field.assign(line, i, last - i);
      if (field.find('"') != std::string::npos)
        throw DataError(where() + ": field " + std::to_string(count + 1) +
                        ": a quote inside an unquoted field; quote the whole field (\"...\") and double inner quotes");
      i = end;
    }
    ++count;
    if (i >= line.size()) break;
    ++i;  // the comma
  }
  out->resize(count);
}

}  // namespace

void SplitCsvFields(const std::string& line, const std::string& file, size_t line_no, std::vector<std::string>* out) {
  Split(line, [&] { return file + ":" + std::to_string(line_no); }, out);
}

std::vector<std::string> SplitCsvFields(const std::string& line, const std::string& where) {
  std::vector<std::string> out;
  Split(line, [&] { return where; }, &out);
  return out;
}

bool IsSkippedCsvLine(const std::string& line) {
  const size_t a = line.find_first_not_of(" \t\r");
  return a == std::string::npos || line[a] == '#';
}

}  // namespace incal
