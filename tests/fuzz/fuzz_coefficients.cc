// libFuzzer harness: the coefficients.yaml reader (what `incal apply` trusts).
#include <cstddef>
#include <cstdint>
#include <string>

#include "base/errors.h"
#include "io/yaml_util.h"
#include "outputs/coefficients_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    incal::CoefficientsFile::FromYaml(incal::YamlReader::Parse(text, "fuzz.yaml"), "fuzz.yaml");
  } catch (const incal::Error&) {
  }
  return 0;
}
