// libFuzzer harness: the fit and design config readers (YAML, strict keys,
// ranges, duplicate keys, angle ranges). Any input must be read or refused
// with an incal Error.
#include <cstddef>
#include <cstdint>
#include <string>

#include "base/errors.h"
#include "fit/fit_config.h"
#include "io/yaml_util.h"
#include "jobs/design_config.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    incal::FitConfigFromYaml(incal::YamlReader::Parse(text, "fuzz.yaml"), "fuzz.yaml");
  } catch (const incal::Error&) {
  }
  try {
    incal::DesignConfigFromYaml(incal::YamlReader::Parse(text, "fuzz.yaml"), "fuzz.yaml");
  } catch (const incal::Error&) {
  }
  return 0;
}
