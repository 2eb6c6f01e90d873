// coefficients.yaml: what a tool's firmware or `incal apply` needs to turn
// raw readings into corrected vectors (docs/formats.md, "coefficients.yaml").
#ifndef INCAL_COEFFICIENTS_FILE_H_
#define INCAL_COEFFICIENTS_FILE_H_

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "fit/fit_config.h"
#include "geometry/axes.h"
#include "geometry/geometry.h"
#include "plugin_host/temperature_terms.h"

namespace YAML {
class Node;
}

namespace incal {

struct CoefficientsFile {
  // 3 adds values_sha256; reads 2 and 1 (no units, tool or version) too.
  static constexpr int kFormatVersion = 3;
  int format_version = kFormatVersion;      // as read
  std::string incal_version;                // of the incal that wrote it
  ToolMetadata tool;
  std::string model_plugin;
  OptionList model_options;
  std::vector<std::pair<std::string, double>> constants;  // model's data-derived constants
  TemperatureSpec temperature;                            // order 0: none
  ReferenceField reference;
  AxisMap axes;                                 // input axis mapping used by the fit
  std::map<std::string, std::string> columns;   // input column renames used by the fit
  double min_inclination_deg = 5.0;
  std::string status;
  // The triads fitted ("gravity", "magnetic"); empty: all of the model's.
  // Parameters of the others are not listed and are not evaluated.
  std::vector<std::string> triads;
  struct Parameter {
    std::string name;
    double value = 0;
    std::optional<double> sigma;
    std::string kind, unit;  // informative: apply takes neither from here
  };
  std::vector<Parameter> parameters;
  // As read: the file's `values_sha256` (empty when absent). The file ends
  // with the SHA-256 of everything above it as incal writes it, so that an
  // edit of any value is seen even without the set's manifest.
  std::string values_sha256;

  std::string ToYaml() const;
  // The SHA-256 (hex) of these values as ToYaml writes them, its last line aside.
  std::string ValuesSha256() const;
  // Read from a file of format 3 or later whose values are not those its
  // values_sha256 was made of (or that lacks one): edited by hand.
  bool EditedAfterWriting() const { return format_version >= 3 && values_sha256 != ValuesSha256(); }
  // The same text through yaml-cpp's emitter, which ToYaml uses only for
  // strings that need quoting or numbers that are not finite (tests compare
  // the two).
  std::string ToYamlByEmitter() const;
  // The emitter's text written directly (its per-scalar checks cost more
  // than a small fit in a batch): when every string is plain and every
  // number finite; nothing otherwise.
  std::optional<std::string> ToYamlWithoutEmitter() const;
  // Reads and validates; ConfigError naming the file and key otherwise.
  static CoefficientsFile Read(const std::string& path);
  // The same from a parsed document (`path` for messages).
  static CoefficientsFile FromYaml(const YAML::Node& root, const std::string& path);

 private:
  static CoefficientsFile ReadChecked(const YAML::Node& root, const std::string& path);
  // Everything but the last line, values_sha256, by either writer.
  std::string Body() const;
  std::string BodyByEmitter() const;
  std::optional<std::string> BodyWithoutEmitter() const;
  static std::string WithChecksum(const std::string& body);
};

}  // namespace incal

#endif  // INCAL_COEFFICIENTS_FILE_H_
