// The normal form and the coefficient table as data (docs/export.md): json
// (the normal form with names, units and direction, for any language) and
// csv (a row per coefficient, for spreadsheets).
#ifndef INCAL_DATA_EXPORTS_H_
#define INCAL_DATA_EXPORTS_H_

#include <string>

#include "export/export_source.h"

namespace incal {

std::string ExportJson(const ExportSource& s);
std::string ExportCsv(const ExportSource& s);

}  // namespace incal

#endif  // INCAL_DATA_EXPORTS_H_
