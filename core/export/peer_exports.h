// Other programs' forms of the correction (docs/export.md): imu_tk's
// calibration text for the accelerometer and an ArduPilot .param file.
#ifndef INCAL_PEER_EXPORTS_H_
#define INCAL_PEER_EXPORTS_H_

#include <string>
#include <vector>

#include "export/export_source.h"

namespace incal {

// imu_tk's CalibratedTriad text: misalignment T (upper-triangular, z the
// reference axis), scale K (diagonal), bias b (raw units), a = T K (r - b).
// The gauge rotation Q (G = Q a) goes to *notes.
std::string ExportImuTk(const ExportSource& s, std::vector<std::string>* notes);

// What an approximate ArduPilot form costs on the fit's stations.
struct ApproximationError {
  size_t stations = 0;
  double inc_deg = 0, tf_deg = 0, azi_deg = 0;  // largest angle differences from incal's
  double gravity = 0, field_nT = 0;             // largest differences of |G| and |B|
};
// With `approximate`, the closest expressible form (least squares over the
// stations) when the model is not expressible; *error says what it costs.
std::string ExportArduPilot(const ExportSource& s, bool approximate, ApproximationError* error,
                            std::vector<std::string>* notes);

}  // namespace incal

#endif  // INCAL_PEER_EXPORTS_H_
