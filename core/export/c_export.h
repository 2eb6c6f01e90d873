// `incal export --format c`: a self-contained C99 header and source (libm
// only) and a test main carrying test vectors (docs/export.md, "c").
#ifndef INCAL_C_EXPORT_H_
#define INCAL_C_EXPORT_H_

#include <string>
#include <vector>

#include "export/export_source.h"
#include "io/output_set.h"

namespace incal {

// The float32 version's worst differences from incal's evaluation over the
// stations (tf and azimuth over stations at or above the fit's minimum
// inclination, as incal's statistics count them).
struct SinglePrecisionError {
  double gravity_relative = 0, field_relative = 0;
  double inc_deg = 0, tf_deg = 0, azi_deg = 0;
};

struct CExport {
  std::vector<OutputFile> files;  // incal_calibration.h, .c, incal_calibration_test.c
  SinglePrecisionError single;    // with single precision only
};

CExport ExportC(const ExportSource& s, bool single_precision);

}  // namespace incal

#endif  // INCAL_C_EXPORT_H_
