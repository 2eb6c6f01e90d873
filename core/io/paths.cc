#include "io/paths.h"

#include <filesystem>

namespace incal {

namespace fs = std::filesystem;

std::string AbsoluteNormalPath(const std::string& path) { return fs::absolute(path).lexically_normal().string(); }

std::string ResolveRelativeTo(const std::string& config_path, const std::string& path) {
  fs::path p(path);
  if (p.is_absolute()) return p.lexically_normal().string();
  return (fs::path(config_path).parent_path() / p).lexically_normal().string();
}

}  // namespace incal
