// Text fields of the CSV files incal reads and writes (RFC 4180).
#ifndef INCAL_CSV_TEXT_H_
#define INCAL_CSV_TEXT_H_

#include <deque>
#include <string>
#include <string_view>
#include <vector>

namespace incal {

// Quoted when it holds a comma, a quote, a line break, leading or trailing
// space or a leading '#'; inner quotes doubled; invalid UTF-8 replaced.
std::string CsvText(const std::string& raw);

// One line's fields: a field may be quoted ("..."), a doubled quote standing
// for one; spaces around a field are trimmed. A quoted field spanning lines,
// a NUL byte or text that is not UTF-8 is a DataError naming `where`.
std::vector<std::string> SplitCsvFields(const std::string& line, const std::string& where);
// The same as views: unquoted fields into `line`, quoted ones (unescaped)
// into *quoted, whose strings are reused; valid until either changes.
// Errors name file:line_no (the message is built only then: this is the
// per-row path of large files).
void SplitCsvFields(std::string_view line, const std::string& file, size_t line_no,
                    std::vector<std::string_view>* out, std::deque<std::string>* quoted);
// Blank lines and lines starting with '#' (after spaces).
bool IsSkippedCsvLine(const std::string& line);
// A line holding a CR before its end is a file whose lines end with CR
// alone (classic Mac OS): read as one line, it would give nonsense columns.
// A DataError naming `where`, saying so.
void RefuseCrLineEndings(const std::string& line, const std::string& where);

}  // namespace incal

#endif  // INCAL_CSV_TEXT_H_
