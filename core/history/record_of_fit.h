// A calibration's record made from the fit in memory, as its output set was
// written: the same record ReadCalibrationRecord reads back from the set's
// files (numbers rounded as the files print them), without reading,
// verifying and parsing the set again. A batch at 1 000 fits per second
// cannot afford to read each set back (docs/history.md, "Speed").
#ifndef INCAL_RECORD_OF_FIT_H_
#define INCAL_RECORD_OF_FIT_H_

#include <string>

#include "fit/fit.h"
#include "history/calibration_record.h"

namespace incal {

// `certificate`: "pass", "fail" or "" (none); `manifest_sha256`: what
// WriteFitOutputs returned for the set in `output_dir`.
CalibrationRecord RecordOfFit(const FitResult& r, const std::string& certificate, const std::string& manifest_sha256,
                              const std::string& output_dir);

}  // namespace incal

#endif  // INCAL_RECORD_OF_FIT_H_
