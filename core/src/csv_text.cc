#include "incal/csv_text.h"

#include "incal/errors.h"
#include "incal/utf8.h"

namespace incal {
namespace {

std::string TrimCsv(const std::string& s) {
  size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  size_t b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

}  // namespace


std::string CsvText(const std::string& raw) {
  const std::string s = ToValidUtf8(raw);
  const bool quote = s.find_first_of(",\"\r\n") != std::string::npos ||
                     (!s.empty() && (s.front() == ' ' || s.back() == ' ' || s.front() == '#'));
  if (!quote) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// One line's fields, RFC 4180 style: a field may be quoted ("..."), with a
// doubled quote standing for one; quotes are removed and commas inside them
// kept. Spaces around a field are trimmed. A line break inside quotes (a
// field spanning lines) is not supported and is refused, as is a NUL byte
// or text that is not UTF-8.
std::vector<std::string> SplitCsvFields(const std::string& line, const std::string& where) {
  if (line.find('\0') != std::string::npos)
    throw DataError(where + ", byte " + std::to_string(line.find('\0') + 1) + ": a NUL byte; this is not a text CSV");
  const size_t bad = InvalidUtf8Offset(line);
  if (bad != std::string::npos)
    throw DataError(where + ", byte " + std::to_string(bad + 1) + ": not valid UTF-8 text");
  std::vector<std::string> out;
  size_t i = 0;
  for (;;) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    std::string field;
    if (i < line.size() && line[i] == '"') {
      const size_t column = out.size() + 1;
      for (++i;; ++i) {
        if (i >= line.size())
          throw DataError(where + ": field " + std::to_string(column) +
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
        throw DataError(where + ": field " + std::to_string(column) + ": text after the closing quote");
    } else {
      const size_t comma = line.find(',', i);
      field = TrimCsv(line.substr(i, comma == std::string::npos ? std::string::npos : comma - i));
      if (field.find('"') != std::string::npos)
        throw DataError(where + ": field " + std::to_string(out.size() + 1) +
                        ": a quote inside an unquoted field; quote the whole field (\"...\") and double inner quotes");
      i = comma == std::string::npos ? line.size() : comma;
    }
    out.push_back(field);
    if (i >= line.size()) break;
    ++i;  // the comma
  }
  return out;
}

bool IsSkippedCsvLine(const std::string& line) {
  const std::string t = TrimCsv(line);
  return t.empty() || t[0] == '#';
}

}  // namespace incal
