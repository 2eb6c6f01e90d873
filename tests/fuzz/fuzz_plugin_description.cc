// libFuzzer harness: the validation of a plugin's description and its
// option keys. The bytes build an incal_plugin (version, size, kind,
// strings or NULL, which table entries are NULL); validation must answer
// without reading through a NULL or past a string, and the option check
// must refuse unknown keys with ConfigError only.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "base/errors.h"
#include "plugin_host/plugin_options.h"
#include "plugin_host/plugin_registry.h"

namespace {
void* Create(const incal_option*, size_t, char*, size_t) { return nullptr; }
int Solve(const incal_problem*, const incal_option*, size_t, double*, incal_solve_summary*, char*, size_t) { return 1; }
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 16) return 0;
  uint32_t head[4];
  std::memcpy(head, data, sizeof head);
  const std::string rest(reinterpret_cast<const char*>(data) + 16, size - 16);
  // rest: name \0 description \0 option \0 option ...
  std::vector<std::string> parts;
  for (size_t start = 0;;) {
    const size_t z = rest.find('\0', start);
    parts.push_back(rest.substr(start, z == std::string::npos ? std::string::npos : z - start));
    if (z == std::string::npos) break;
    start = z + 1;
  }
  std::vector<const char*> options;
  for (size_t i = 2; i < parts.size(); ++i) options.push_back(parts[i].c_str());
  options.push_back(nullptr);
  incal_model_api model{};
  // Bits of head[3] say which model entries are set (the rest stay NULL).
  void** entries = reinterpret_cast<void**>(&model);
  for (size_t i = 0; i < sizeof model / sizeof(void*); ++i)
    if (head[3] & (1u << (i % 32))) entries[i] = reinterpret_cast<void*>(&Create);
  incal_solver_api solver{1, nullptr, (head[3] & 0x80000000u) ? &Solve : nullptr};
  incal_plugin p{};
  p.abi_version = head[0] % 4;
  p.struct_size = (head[1] & 1) ? static_cast<uint32_t>(sizeof(incal_plugin)) : head[1];
  p.kind = head[2] % 4;
  p.name = parts.size() > 0 && !(head[2] & 0x100) ? parts[0].c_str() : nullptr;
  p.description = parts.size() > 1 && !(head[2] & 0x200) ? parts[1].c_str() : nullptr;
  p.option_names = (head[2] & 0x400) ? nullptr : options.data();
  p.model = (head[2] & 0x800) ? nullptr : &model;
  p.solver = (head[2] & 0x1000) ? nullptr : &solver;
  p.concurrency = (head[2] >> 13) % 3;
  const std::string problem = incal::ValidatePluginDescription(p);
  if (problem.empty()) {
    incal::OptionList given;
    for (size_t i = 2; i < parts.size(); ++i) given.emplace_back(parts[i] + (head[3] & 1 ? "x" : ""), "1");
    try {
      incal::CheckPluginOptionKeys(p, given, "fuzz: model.options");
    } catch (const incal::ConfigError&) {
    }
  }
  return 0;
}
