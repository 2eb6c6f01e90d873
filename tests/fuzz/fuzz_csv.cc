// libFuzzer harness: the dataset CSV reader. Any input must either parse or
// be refused with incal's DataError; nothing else may escape, crash or leak.
#include <cstddef>
#include <cstdint>
#include <string>

#include "base/errors.h"
#include "data/dataset.h"
#include "io/input_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  incal::DatasetSpec spec;
  spec.path = "fuzz.csv";
  // The first byte chooses what the job requires, so all paths are reached.
  incal::DatasetRequirements need;
  const uint8_t flags = size ? data[0] : 0;
  need.gravity = flags & 1;
  need.magnetic = flags & 2;
  need.angles = flags & 4;
  need.temp = flags & 8;
  if (flags & 16) spec.columns["gx"] = "ax";
  try {
    incal::TextLines lines(text);
    incal::ParseDataset(lines, spec, need, flags & 32 ? 2 : 1);  // the parallel reader too
  } catch (const incal::DataError&) {
  }
  return 0;
}
