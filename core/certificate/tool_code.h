// A tool code: the 1-sigma sensor error magnitudes a tool's surveys are
// computed with (the ISCWSA MWD tool codes, or a lab's own), read from YAML
// (docs/certificate.md, "Tool codes").
#ifndef INCAL_CERTIFICATE_TOOL_CODE_H_
#define INCAL_CERTIFICATE_TOOL_CODE_H_

#include <optional>
#include <string>
#include <vector>

#include "certificate/sensor_terms.h"

namespace incal {

// Misalignment of the magnetometer to the accelerometer has no ISCWSA term;
// multi-station analysis uses a prior of about 0.00035 rad per axis.
constexpr double kDefaultMisalignmentDeg = 0.02;

struct ToolCodeTerm {
  const SensorTerm* term = nullptr;
  double sigma = 0;                  // 1 sigma, in the term's unit
  std::optional<double> tolerance;   // overrides the certificate's fraction x sigma
  bool defaulted = false;            // the misalignment default, not in the file
};

struct ToolCode {
  std::string path, name, source;
  std::vector<ToolCodeTerm> terms;  // in AllSensorTerms() order
  bool has_gravity = false, has_magnetic = false;  // terms of each triad given

  // The term of that name, or null when the tool code has none.
  const ToolCodeTerm* Find(const std::string& name) const;
};

// ConfigError naming the file and key for an unknown term, a missing,
// negative or non-finite magnitude, or a unit other than the term's.
// A tool code with magnetometer terms gets MMX, MMY and MMZ at
// kDefaultMisalignmentDeg unless it gives them.
ToolCode ReadToolCode(const std::string& path);
ToolCode ToolCodeFromText(const std::string& yaml, const std::string& path);

}  // namespace incal

#endif  // INCAL_CERTIFICATE_TOOL_CODE_H_
