#include "incal/csv_text.h"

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

}  // namespace incal
