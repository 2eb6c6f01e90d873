// Text fields of the CSV files incal writes (RFC 4180).
#ifndef INCAL_CSV_TEXT_H_
#define INCAL_CSV_TEXT_H_

#include <string>

namespace incal {

// Quoted when it holds a comma, a quote, a line break, leading or trailing
// space or a leading '#'; inner quotes doubled; invalid UTF-8 replaced.
std::string CsvText(const std::string& raw);

}  // namespace incal

#endif  // INCAL_CSV_TEXT_H_
